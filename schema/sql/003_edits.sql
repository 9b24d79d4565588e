-- 003: hand edits. Every edit the editor saves is recorded (time, object, before and after), so that a
-- regenerated map can have them re-applied (`lanemap generate --keep-edits`). See schema/README.md.
CREATE TABLE edits (
  id          INTEGER PRIMARY KEY,
  time        TEXT NOT NULL,               -- ISO 8601 UTC
  object      TEXT NOT NULL CHECK (object IN ('marking', 'junction')),
  object_id   INTEGER NOT NULL,            -- row id when the edit was made
  action      TEXT NOT NULL CHECK (action IN ('modify', 'create', 'delete', 'review')),
  osm_way_id  BIGINT,                      -- stable keys to find the object again after regeneration
  position    INTEGER,
  before_json TEXT,                        -- {"geometry": [[lon, lat], ...], "marking": ..., "style": ...} or {"review_status": ...}
  after_json  TEXT
);
CREATE INDEX edits_object ON edits (object, object_id);
