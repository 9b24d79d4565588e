-- 007: paint across the road: stop lines, give-way lines and pedestrian crossings (issue 15). Lane
-- lines stay in `markings`; these run across the lanes, so they have their own layer. The geometry is
-- the line's centre across the carriageway, left to right looking along the road; `depth_m` is how far
-- the paint reaches along the road (a stop line's width, a crossing's band), `style` how it is painted
-- (`zebra`: stripes along the road over the band; `lines`: two transverse lines at the band's edges).
CREATE TABLE transverse_markings (
  id          INTEGER PRIMARY KEY,
  road_id     INTEGER NOT NULL REFERENCES roads (id) ON DELETE CASCADE,
  osm_node_id BIGINT NOT NULL,
  kind        TEXT NOT NULL CHECK (kind IN ('stop_line', 'give_way_line', 'crossing')),
  style       TEXT NOT NULL CHECK (style IN ('solid', 'dashed', 'zebra', 'lines')),
  direction   TEXT NOT NULL CHECK (direction IN ('forward', 'backward', 'both')),
  depth_m     REAL NOT NULL CHECK (depth_m > 0),
  source      TEXT NOT NULL
);
SELECT AddGeometryColumn('transverse_markings', 'geom', 4326, 'LINESTRING', 'XY', 1);
SELECT CreateSpatialIndex('transverse_markings', 'geom');
CREATE INDEX transverse_markings_road_id ON transverse_markings (road_id);
