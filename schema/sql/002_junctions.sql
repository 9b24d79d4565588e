-- 002: the road graph and junction areas. See schema/README.md.
ALTER TABLE roads ADD COLUMN from_node BIGINT;
ALTER TABLE roads ADD COLUMN to_node BIGINT;
ALTER TABLE roads ADD COLUMN junction_id INTEGER;

CREATE TABLE junctions (
  id            INTEGER PRIMARY KEY,
  osm_node_ids  TEXT NOT NULL,
  degree        INTEGER NOT NULL,
  kind          TEXT NOT NULL CHECK (kind IN ('crossroads', 'T', 'roundabout', 'merge', 'diverge', 'other')),
  complexity    REAL NOT NULL,
  review_status TEXT NOT NULL DEFAULT 'unreviewed' CHECK (review_status IN ('unreviewed', 'reviewed', 'needs_fix'))
);
SELECT AddGeometryColumn('junctions', 'geom', 4326, 'POLYGON', 'XY', 1);
SELECT CreateSpatialIndex('junctions', 'geom');
CREATE INDEX junctions_review ON junctions (review_status, complexity);
