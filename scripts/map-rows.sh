#!/usr/bin/env bash
# scripts/map-rows.sh MAP.sqlite: every row of a map's tables as text, sorted, with row ids replaced
# by what they stand for (a road by its OSM way and end nodes, a junction by its nodes, a marking by
# its road and position): two maps with the same content print the same, whatever order their rows
# were written in (lanemap merge against a one-run map, tests/cli/regions.sh). Meta is left out.
set -euo pipefail
[ -f "${1:-}" ] || { echo "lanemap: error: usage: scripts/map-rows.sh MAP.sqlite" >&2; exit 1; }
sqlite3 -batch -noheader -separator '|' "$1" <<'SQL' | LC_ALL=C sort
CREATE TEMP VIEW rk AS SELECT r.id AS id, r.osm_way_id || ':' || r.from_node || ':' || r.to_node AS k FROM roads r;
SELECT 'road', r.osm_way_id, r.highway, r.name, r.oneway, r.lanes_forward, r.lanes_backward, r.lanes_both_ways, r.lane_count,
       r.width, r.centre_offset, r.placement, r.layout, r.tags, hex(r.geom), r.from_node, r.to_node, j.osm_node_ids
  FROM roads r LEFT JOIN junctions j ON j.id = r.junction_id;
SELECT 'marking', k, m.osm_way_id, m.marking, m.style, m.position, m.offset_m, hex(m.geom) FROM markings m JOIN rk ON rk.id = m.road_id;
SELECT 'junction', osm_node_ids, degree, kind, complexity, review_status, review_reason, hex(geom) FROM junctions;
SELECT 'across', k, t.osm_node_id, t.kind, t.style, t.direction, t.depth_m, t.source, hex(t.geom) FROM transverse_markings t JOIN rk ON rk.id = t.road_id;
SELECT 'symbol', k, s.osm_way_id, s.lane, s.kind, s.value, s.direction, s.bearing_deg, s.length_m, hex(s.geom) FROM surface_symbols s JOIN rk ON rk.id = s.road_id;
SELECT 'successor', a.k || '#' || ma.position || '#' || hex(ma.geom), b.k || '#' || mb.position || '#' || hex(mb.geom)
  FROM marking_successors x JOIN markings ma ON ma.id = x.marking_id JOIN markings mb ON mb.id = x.successor_id
  JOIN rk a ON a.id = ma.road_id JOIN rk b ON b.id = mb.road_id;
SELECT 'edit', time, object, action, osm_way_id, position, before_json, after_json FROM edits;
SQL
