# lanemap validate: the sample town is clean; damage made by hand is found, with exit code 1.
source "$(dirname "$0")/lib.sh"
MAP="$WORK/town.sqlite"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" -q || { fail "generate"; finish; }
"$LANEMAP" validate "$MAP" >"$WORK/v.txt"
check "the sample town validates with no finding ($(tail -1 "$WORK/v.txt"))" test $? -eq 0
check "JSON output" bash -c "'$LANEMAP' validate '$MAP' --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"findings\"] == [], d'"

# A marking drawn straight across Hauptstrasse's lines, away from any junction.
cp "$MAP" "$WORK/crossed.sqlite"
sql "$WORK/crossed.sqlite" "INSERT INTO markings (road_id, osm_way_id, marking, style, position, offset_m, geom)
  SELECT id, osm_way_id, 'middle', 'solid', 0, 0, MakeLine(MakePoint(8.4990, 46.9990, 4326), MakePoint(8.5010, 46.9990, 4326))
  FROM roads WHERE name = 'Hauptstrasse' LIMIT 1" >/dev/null
"$LANEMAP" validate "$WORK/crossed.sqlite" --json >"$WORK/crossed.json"
check "a crossing marking fails validation" test $? -eq 1
check "reported as crossing" grep -q '"kind": "crossing"' "$WORK/crossed.json"

# A marking moved by 30 cm at a way split (the motorway's taper from 3 to 2 lanes) opens a gap.
cp "$MAP" "$WORK/gap.sqlite"
sql "$WORK/gap.sqlite" "UPDATE markings SET geom = ST_Translate(geom, 0.000004, 0, 0)
  WHERE id = (SELECT min(id) FROM markings WHERE osm_way_id = 1002)" >/dev/null
"$LANEMAP" validate "$WORK/gap.sqlite" --json >"$WORK/gap.json"
check "a moved marking fails validation" test $? -eq 1
check "reported as a gap or crossing" grep -qE '"kind": "(gap_at_split|crossing|inside_junction)"' "$WORK/gap.json"

# A marking running through a junction area.
cp "$MAP" "$WORK/inside.sqlite"
# (of a road that meets the junction: its lines must stop at the area)
sql "$WORK/inside.sqlite" "INSERT INTO markings (road_id, osm_way_id, marking, style, position, offset_m, geom)
  SELECT r.id, r.osm_way_id, 'middle', 'solid', 0, 0,
         MakeLine(ST_PointN(ST_ExteriorRing(j.geom), 1), ST_Centroid(j.geom))
  FROM junctions j, json_each(j.osm_node_ids) n JOIN roads r ON r.to_node = n.value OR r.from_node = n.value
  ORDER BY j.id LIMIT 1" >/dev/null
"$LANEMAP" validate "$WORK/inside.sqlite" --json >"$WORK/inside.json"
check "a marking inside a junction fails validation" test $? -eq 1
check "reported as inside_junction" grep -q '"kind": "inside_junction"' "$WORK/inside.json"
finish
