-- 009: the editor edits paint across the road too (stop lines, crossings): `edits.object` may be
-- 'transverse' (object_id its transverse_markings row; before/after JSON carry an "across" object with
-- kind, style, direction, depth and the OSM node). SQLite cannot change a CHECK in place: the table is
-- rebuilt with its rows.
CREATE TABLE edits_009 (
  id          INTEGER PRIMARY KEY,
  time        TEXT NOT NULL,
  object      TEXT NOT NULL CHECK (object IN ('marking', 'junction', 'transverse')),
  object_id   INTEGER NOT NULL,
  action      TEXT NOT NULL CHECK (action IN ('modify', 'create', 'delete', 'review')),
  osm_way_id  BIGINT,
  position    INTEGER,
  before_json TEXT,
  after_json  TEXT
);
INSERT INTO edits_009 (id, time, object, object_id, action, osm_way_id, position, before_json, after_json)
  SELECT id, time, object, object_id, action, osm_way_id, position, before_json, after_json FROM edits;
DROP TABLE edits;
ALTER TABLE edits_009 RENAME TO edits;
CREATE INDEX edits_object ON edits (object, object_id);
