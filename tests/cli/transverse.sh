# Paint across the road (stop lines, give-way lines, crossings) through the whole chain: a small OSM
# file with known answers (signals on a junction node, a stop sign, a zebra on a node, an untagged
# road node of a footway=crossing way with crossing=marked, an unmarked crossing), then the real
# streets of the KITTI drive in Karlsruhe; the exports, the GeoPackage and the tiles carry them.
source "$(dirname "$0")/lib.sh"

cat >"$WORK/cross.osm" <<'OSM'
<?xml version='1.0' encoding='UTF-8'?>
<osm version='0.6' generator='lanemap test'>
  <bounds minlat='49.0080' minlon='8.4180' maxlat='49.0120' maxlon='8.4240'/>
  <node id='1' lat='49.0100' lon='8.4190'/>
  <node id='2' lat='49.0100' lon='8.4210'><tag k='highway' v='traffic_signals'/></node>
  <node id='3' lat='49.0100' lon='8.4220'><tag k='highway' v='crossing'/><tag k='crossing' v='zebra'/></node>
  <node id='4' lat='49.0100' lon='8.4230'/>
  <node id='5' lat='49.0090' lon='8.4210'/>
  <node id='6' lat='49.0098' lon='8.4210'><tag k='highway' v='stop'/></node>
  <node id='7' lat='49.0110' lon='8.4210'/>
  <node id='8' lat='49.0104' lon='8.4210'/>
  <node id='9' lat='49.0104' lon='8.4209'/>
  <node id='10' lat='49.0104' lon='8.4211'/>
  <node id='11' lat='49.0100' lon='8.4200'><tag k='highway' v='crossing'/><tag k='crossing' v='unmarked'/></node>
  <way id='100'><nd ref='1'/><nd ref='11'/><nd ref='2'/><nd ref='3'/><nd ref='4'/><tag k='highway' v='residential'/></way>
  <way id='101'><nd ref='5'/><nd ref='6'/><nd ref='2'/><nd ref='8'/><nd ref='7'/><tag k='highway' v='residential'/></way>
  <way id='102'><nd ref='9'/><nd ref='8'/><nd ref='10'/><tag k='highway' v='footway'/><tag k='footway' v='crossing'/><tag k='crossing' v='marked'/></way>
</osm>
OSM
"$LANEMAP" generate "$WORK/cross.osm" -o "$WORK/cross.sqlite" --json >"$WORK/cross.json" 2>"$WORK/cross.err"
check "generate the crossroads" [ $? -eq 0 ]
count() { python3 -c "import json,sys; print(json.load(open('$WORK/cross.json'))['transverse']['$1'])"; }
# Signals on the junction node: a stop line on each of the four approaches, the south one the stop
# sign's (merged); the zebra node and the footway's road node: two crossings; the unmarked one left out.
check "four stop lines" [ "$(count stop_lines)" = 4 ]
check "one merged into the stop sign's" [ "$(count merged)" = 1 ]
check "two crossings" [ "$(count crossings)" = 2 ]
check "one unmarked crossing left out" [ "$(count unmarked_crossings)" = 1 ]
check "the footway's road node is a zebra" [ "$(sql "$WORK/cross.sqlite" "SELECT style FROM transverse_markings WHERE osm_node_id = 8")" = zebra ]
check "the stop sign's line faces the junction" \
  [ "$(sql "$WORK/cross.sqlite" "SELECT direction FROM transverse_markings WHERE osm_node_id = 6")" = forward ]
# A stop line spans one lane (3 m) and lies outside the junction area; a crossing the carriageway (6 m).
check "stop lines one lane wide" [ "$(sql "$WORK/cross.sqlite" "SELECT count(*) FROM transverse_markings WHERE kind = 'stop_line' AND abs(ST_Length(geom, 1) - 3.0) < 0.05")" = 4 ]
check "crossings the carriageway wide" [ "$(sql "$WORK/cross.sqlite" "SELECT count(*) FROM transverse_markings WHERE kind = 'crossing' AND abs(ST_Length(geom, 1) - 6.0) < 0.05")" = 2 ]
check "no stop line inside the junction area" [ "$(sql "$WORK/cross.sqlite" "SELECT count(*) FROM transverse_markings t, junctions j WHERE t.kind = 'stop_line' AND ST_Intersects(t.geom, j.geom)")" = 0 ]
"$LANEMAP" info "$WORK/cross.sqlite" --json >"$WORK/info.json"
check "info counts them" python3 -c "import json; j=json.load(open('$WORK/info.json')); assert j['transverse_markings']==6 and j['transverse_by_kind']=={'crossing':2,'stop_line':4}, j"
"$LANEMAP" export "$WORK/cross.sqlite" -o "$WORK/cross.export.osm" --quiet
check "OSM export: stop lines" [ "$(grep -c "k='marking' v='stop_line'" "$WORK/cross.export.osm")" = 4 ]
check "OSM export: crossings with their node" grep -q "k='source:osm_node_id' v='3'" "$WORK/cross.export.osm"
"$LANEMAP" export "$WORK/cross.sqlite" -o "$WORK/cross.geojson" --quiet
check "GeoJSON export: six across the road" python3 -c "import json; f=json.load(open('$WORK/cross.geojson'))['features']; assert sum(1 for x in f if x['properties']['layer']=='transverse')==6"
"$LANEMAP" generate "$WORK/cross.osm" -o "$WORK/cross.gpkg" --quiet
"$LANEMAP" info "$WORK/cross.gpkg" --json >"$WORK/info.gpkg.json"
check "GeoPackage keeps them" python3 -c "import json; assert json.load(open('$WORK/info.gpkg.json'))['transverse_markings']==6"
"$LANEMAP" tiles "$WORK/cross.sqlite" -o "$WORK/cross.mbtiles" --quiet
check "tiles: a transverse layer" [ "$(sqlite3 "$WORK/cross.mbtiles" "SELECT value FROM metadata WHERE name='json'" | grep -c '"id":"transverse"')" = 1 ]
"$LANEMAP" export "$WORK/cross.sqlite" -o "$WORK/cross.lanelet2.osm" --quiet
check "Lanelet2 export: stop_line line strings" [ "$(grep -c "k='type' v='stop_line'" "$WORK/cross.lanelet2.osm")" = 4 ]
check "Lanelet2 export: zebra_marking line strings" [ "$(grep -c "k='type' v='zebra_marking'" "$WORK/cross.lanelet2.osm")" = 2 ]
"$LANEMAP" import-lanelet2 "$WORK/cross.lanelet2.osm" -o "$WORK/cross.back.sqlite" --quiet 2>/dev/null
check "import-lanelet2 reads the stop lines back" [ "$(sql "$WORK/cross.back.sqlite" "SELECT count(*) FROM roads WHERE name = 'stop_line'")" = 4 ]

# The real streets of the KITTI drive (2015 OSM: give-way signs, signals, crossings).
if [ -e "$DATA/osm/karlsruhe-kitti-0001-2015.osm" ]; then
  "$LANEMAP" generate "$DATA/osm/karlsruhe-kitti-0001-2015.osm" -o "$WORK/ka.sqlite" --json >"$WORK/ka.json" 2>/dev/null
  check "Karlsruhe: generate" [ $? -eq 0 ]
  python3 -c "import json; t=json.load(open('$WORK/ka.json'))['transverse']; print('Karlsruhe:', t)"
  check "Karlsruhe: stop and give-way lines" python3 -c "import json; t=json.load(open('$WORK/ka.json'))['transverse']; assert t['stop_lines']+t['give_way_lines']>=3, t"
  check "Karlsruhe: every line 1-30 m across" [ "$(sql "$WORK/ka.sqlite" "SELECT count(*) FROM transverse_markings WHERE ST_Length(geom, 1) < 1 OR ST_Length(geom, 1) > 30")" = 0 ]
  check "Karlsruhe: no stop or give-way line inside a junction area" [ "$(sql "$WORK/ka.sqlite" "SELECT count(*) FROM transverse_markings t, junctions j WHERE t.kind <> 'crossing' AND ST_Intersects(t.geom, j.geom)")" = 0 ]
else
  echo "SKIP (part): shared data missing: $DATA/osm/karlsruhe-kitti-0001-2015.osm"
fi
finish
