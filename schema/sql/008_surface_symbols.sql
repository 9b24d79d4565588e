-- 008: symbols painted on the road surface (issue 15): turn arrows from turn:lanes and the symbols of
-- a lane's type (the "BUS" text of a bus lane, the bicycle of a cycle lane). Each is a point in the
-- middle of its lane with the bearing the traffic drives (degrees clockwise from north, [0, 360)) and
-- the symbol's length along the lane; `value` is what it shows: the turns of an arrow as OSM's
-- turn:lanes lists them ("left;through"), the text or symbol name otherwise.
CREATE TABLE surface_symbols (
  id          INTEGER PRIMARY KEY,
  road_id     INTEGER NOT NULL REFERENCES roads (id) ON DELETE CASCADE,
  osm_way_id  BIGINT NOT NULL,
  lane        INTEGER NOT NULL CHECK (lane >= 0),
  kind        TEXT NOT NULL CHECK (kind IN ('arrow', 'bus', 'bicycle')),
  value       TEXT NOT NULL,
  direction   TEXT NOT NULL CHECK (direction IN ('forward', 'backward')),
  bearing_deg REAL NOT NULL CHECK (bearing_deg >= 0 AND bearing_deg < 360),
  length_m    REAL NOT NULL CHECK (length_m > 0)
);
SELECT AddGeometryColumn('surface_symbols', 'geom', 4326, 'POINT', 'XY', 1);
SELECT CreateSpatialIndex('surface_symbols', 'geom');
CREATE INDEX surface_symbols_road_id ON surface_symbols (road_id);
