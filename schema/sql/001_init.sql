-- 001: the first map schema: meta, roads, markings. See schema/README.md.
-- OSM ids are declared BIGINT so that GDAL reads them as 64-bit fields (SQLite stores them alike).
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

CREATE TABLE roads (
  id              INTEGER PRIMARY KEY,
  osm_way_id      BIGINT NOT NULL,
  highway         TEXT NOT NULL,
  name            TEXT,
  oneway          INTEGER NOT NULL CHECK (oneway IN (-1, 0, 1)),
  lanes_forward   INTEGER NOT NULL,
  lanes_backward  INTEGER NOT NULL,
  lanes_both_ways INTEGER NOT NULL,
  lane_count      INTEGER NOT NULL,
  width           REAL NOT NULL,
  centre_offset   REAL NOT NULL,
  placement       TEXT,
  layout          TEXT NOT NULL,
  tags            TEXT NOT NULL
);
SELECT AddGeometryColumn('roads', 'geom', 4326, 'LINESTRING', 'XY', 1);
SELECT CreateSpatialIndex('roads', 'geom');
CREATE INDEX roads_osm_way_id ON roads (osm_way_id);

CREATE TABLE markings (
  id         INTEGER PRIMARY KEY,
  road_id    INTEGER NOT NULL REFERENCES roads (id) ON DELETE CASCADE,
  osm_way_id BIGINT NOT NULL,
  marking    TEXT NOT NULL CHECK (marking IN ('middle', 'border')),
  style      TEXT NOT NULL CHECK (style IN ('solid', 'dashed', 'double_solid', 'solid_dashed', 'dashed_solid', 'none')),
  position   INTEGER NOT NULL CHECK (position >= 0),
  offset_m   REAL NOT NULL
);
SELECT AddGeometryColumn('markings', 'geom', 4326, 'LINESTRING', 'XY', 1);
SELECT CreateSpatialIndex('markings', 'geom');
CREATE INDEX markings_road_id ON markings (road_id);
CREATE INDEX markings_osm_way_id ON markings (osm_way_id);
