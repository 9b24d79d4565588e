# Turn arrows and lane symbols through the whole chain: a small OSM file with known answers (a
# crossroads whose south approach has two lanes with turn:lanes and a stop sign, an east arm with a
# bus lane and a cycle lane), then Liechtenstein's real turn lanes; the exports, the GeoPackage and
# the tiles carry them.
source "$(dirname "$0")/lib.sh"

cat >"$WORK/turns.osm" <<'OSM'
<?xml version='1.0' encoding='UTF-8'?>
<osm version='0.6' generator='lanemap test'>
  <bounds minlat='49.0080' minlon='8.4180' maxlat='49.0120' maxlon='8.4240'/>
  <node id='1' lat='49.0100' lon='8.4180'/>
  <node id='2' lat='49.0100' lon='8.4210'/>
  <node id='3' lat='49.0100' lon='8.4240'/>
  <node id='4' lat='49.0085' lon='8.4210'/>
  <node id='5' lat='49.0097' lon='8.4210'><tag k='highway' v='stop'/></node>
  <node id='6' lat='49.0115' lon='8.4210'/>
  <way id='100'><nd ref='1'/><nd ref='2'/><tag k='highway' v='residential'/></way>
  <way id='101'><nd ref='2'/><nd ref='3'/><tag k='highway' v='secondary'/><tag k='oneway' v='yes'/><tag k='lanes' v='2'/><tag k='busway:right' v='lane'/><tag k='cycleway:left' v='lane'/></way>
  <way id='102'><nd ref='4'/><nd ref='5'/><nd ref='2'/><nd ref='6'/><tag k='highway' v='residential'/><tag k='lanes' v='3'/><tag k='lanes:forward' v='2'/><tag k='lanes:backward' v='1'/><tag k='turn:lanes:forward' v='left|through;right'/><tag k='turn:lanes:backward' v='none'/></way>
</osm>
OSM
"$LANEMAP" generate "$WORK/turns.osm" -o "$WORK/turns.sqlite" --json >"$WORK/turns.json" 2>"$WORK/turns.err"
check "generate the crossroads" [ $? -eq 0 ]
count() { python3 -c "import json,sys; print(json.load(open('$WORK/turns.json'))['symbols']['$1'])"; }
check "two turn arrows" [ "$(count arrows)" = 2 ]
# The east arm is 219 m long: its bus lane's text where it begins and 100 m on.
check "two bus lane symbols" [ "$(count bus)" = 2 ]
check "100 m apart" [ "$(sql "$WORK/turns.sqlite" "SELECT round(ST_Distance(a.geom, b.geom, 1)) FROM surface_symbols a, surface_symbols b WHERE a.kind = 'bus' AND b.kind = 'bus' AND a.id < b.id")" = 100.0 ]
check "cycle lane symbols" [ "$(count bicycle)" -ge 1 ]
check "the arrows read as tagged" [ "$(sql "$WORK/turns.sqlite" "SELECT group_concat(value, '|') FROM (SELECT value FROM surface_symbols WHERE kind = 'arrow' ORDER BY lane)")" = "left|through;right" ]
check "the arrows face north, in the northbound lanes" [ "$(sql "$WORK/turns.sqlite" "SELECT count(*) FROM surface_symbols WHERE kind = 'arrow' AND direction = 'forward' AND (bearing_deg < 1 OR bearing_deg > 359)")" = 2 ]
# Before the stop line: south of it, within 3-10 m.
check "the arrows stand 3-10 m before the stop line" [ "$(sql "$WORK/turns.sqlite" "SELECT count(*) FROM surface_symbols s, transverse_markings t WHERE s.kind = 'arrow' AND t.kind = 'stop_line' AND ST_Y(s.geom) < ST_Y(ST_Centroid(t.geom)) AND ST_Distance(s.geom, t.geom, 1) BETWEEN 3 AND 10")" = 2 ]
check "no symbol inside a junction area" [ "$(sql "$WORK/turns.sqlite" "SELECT count(*) FROM surface_symbols s, junctions j WHERE ST_Within(s.geom, j.geom)")" = 0 ]
check "the bus text faces east" [ "$(sql "$WORK/turns.sqlite" "SELECT count(*) FROM surface_symbols WHERE kind = 'bus' AND value = 'BUS' AND abs(bearing_deg - 90) < 1")" = 2 ]
"$LANEMAP" info "$WORK/turns.sqlite" --json >"$WORK/info.json"
check "info counts them" python3 -c "import json; j=json.load(open('$WORK/info.json')); assert j['surface_symbols']==sum(j['symbols_by_kind'].values())>=4 and j['symbols_by_kind']['arrow']==2, j"
"$LANEMAP" export "$WORK/turns.sqlite" -o "$WORK/turns.export.osm" --quiet
check "OSM export: arrow nodes with turn and direction" [ "$(grep -c "k='marking' v='arrow'" "$WORK/turns.export.osm")" = 2 ]
check "OSM export: the turn tag" grep -q "k='turn' v='through;right'" "$WORK/turns.export.osm"
"$LANEMAP" export "$WORK/turns.sqlite" -o "$WORK/turns.geojson" --quiet
check "GeoJSON export: symbols as points" python3 -c "import json; f=json.load(open('$WORK/turns.geojson'))['features']; s=[x for x in f if x['properties']['layer']=='symbol']; assert len(s)>=4 and all(x['geometry']['type']=='Point' for x in s), s"
"$LANEMAP" export "$WORK/turns.sqlite" -o "$WORK/turns.lanelet2.osm" --quiet
check "Lanelet2 export: arrows" [ "$(grep -c "k='type' v='arrow'" "$WORK/turns.lanelet2.osm")" = 2 ]
check "Lanelet2 export: straight_right" grep -q "k='subtype' v='straight_right'" "$WORK/turns.lanelet2.osm"
check "Lanelet2 export: the stop sign as a regulatory element with its stop line" python3 - "$WORK/turns.lanelet2.osm" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
ways = {w.get('id'): {t.get('k'): t.get('v') for t in w.findall('tag')} for w in root.findall('way')}
rels = root.findall('relation')
regs = [r for r in rels if {t.get('k'): t.get('v') for t in r.findall('tag')}.get('type') == 'regulatory_element']
assert len(regs) == 1, len(regs)
roles = {m.get('role'): m.get('ref') for m in regs[0].findall('member')}
assert ways[roles['ref_line']]['type'] == 'stop_line' and ways[roles['refers']]['type'] == 'traffic_sign', roles
users = [r for r in rels if any(m.get('role') == 'regulatory_element' and m.get('ref') == regs[0].get('id') for m in r.findall('member'))]
assert len(users) == 2, len(users)  # the two northbound lanes
assert all({t.get('k'): t.get('v') for t in u.findall('tag')}.get('type') == 'lanelet' for u in users)
PY
"$LANEMAP" generate "$WORK/turns.osm" -o "$WORK/turns.gpkg" --quiet
"$LANEMAP" info "$WORK/turns.gpkg" --json >"$WORK/info.gpkg.json"
check "GeoPackage keeps them" python3 -c "import json; a=json.load(open('$WORK/info.json')); b=json.load(open('$WORK/info.gpkg.json')); assert a['symbols_by_kind']==b['symbols_by_kind'], (a, b)"
"$LANEMAP" tiles "$WORK/turns.sqlite" -o "$WORK/turns.mbtiles" --quiet
check "tiles: a symbols layer" [ "$(sqlite3 "$WORK/turns.mbtiles" "SELECT value FROM metadata WHERE name='json'" | grep -c '"id":"symbols"')" = 1 ]

# --lines-only: the same lane lines, nothing across the road or in the lanes.
"$LANEMAP" generate "$WORK/turns.osm" -o "$WORK/lines.sqlite" --lines-only -q
check "--lines-only: no symbols, nothing across the road" [ "$(sql "$WORK/lines.sqlite" "SELECT (SELECT count(*) FROM surface_symbols) + (SELECT count(*) FROM transverse_markings)")" = 0 ]
check "--lines-only: the same lane lines" [ "$(sql "$WORK/lines.sqlite" "SELECT group_concat(hex(geom)) FROM (SELECT geom FROM markings ORDER BY id)")" = "$(sql "$WORK/turns.sqlite" "SELECT group_concat(hex(geom)) FROM (SELECT geom FROM markings ORDER BY id)")" ]

# Liechtenstein's real turn lanes.
if [ -e "$DATA/osm/liechtenstein-2022-07.osm.pbf" ]; then
  "$LANEMAP" generate "$DATA/osm/liechtenstein-2022-07.osm.pbf" -o "$WORK/li.sqlite" --json >"$WORK/li.json" 2>/dev/null
  check "Liechtenstein: generate" [ $? -eq 0 ]
  python3 -c "import json; print('Liechtenstein:', json.load(open('$WORK/li.json'))['symbols'])"
  check "Liechtenstein: arrows from turn:lanes" python3 -c "import json; s=json.load(open('$WORK/li.json'))['symbols']; assert s['arrows']>=30 and s['bicycle']>=50, s"
  # Each arrow lies between the two lines of its lane, 1 m or more from either.
  check "Liechtenstein: every arrow inside its lane" [ "$(sql "$WORK/li.sqlite" "SELECT count(*) FROM surface_symbols s JOIN markings a ON a.road_id = s.road_id AND a.position = s.lane JOIN markings b ON b.road_id = s.road_id AND b.position = s.lane + 1 WHERE s.kind = 'arrow' AND (ST_Distance(s.geom, a.geom, 1) < 1.0 OR ST_Distance(s.geom, b.geom, 1) < 1.0 OR ST_Distance(s.geom, a.geom, 1) + ST_Distance(s.geom, b.geom, 1) > 6.0)")" = 0 ]
  check "Liechtenstein: no arrow inside a junction area" [ "$(sql "$WORK/li.sqlite" "SELECT count(*) FROM surface_symbols s, junctions j WHERE s.kind = 'arrow' AND ST_Within(s.geom, j.geom)")" = 0 ]
else
  echo "SKIP (part): shared data missing: $DATA/osm/liechtenstein-2022-07.osm.pbf"
fi
finish
