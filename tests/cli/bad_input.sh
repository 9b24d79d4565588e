# Bad input: a one-line error, exit 1, and no output file.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
check_no_output() { # NAME
  check "$1: no output or temporary file" test -z "$(ls -A "$WORK/out" 2>/dev/null)"
}
mkdir -p out

expect_error "missing input" "$LANEMAP" generate "$WORK/none.osm.pbf" -o out/map.sqlite
check_no_output "missing input"
echo "this is just text, not protobuf" >"$WORK/text.pbf"
expect_error "text file renamed .pbf" "$LANEMAP" generate "$WORK/text.pbf" -o out/map.sqlite
check_no_output "text file renamed .pbf"
: >"$WORK/empty.osm"
expect_error "empty .osm" "$LANEMAP" generate "$WORK/empty.osm" -o out/map.sqlite
check_no_output "empty .osm"
printf '<osm version="0.6"><node id="1" lat="47" lon="9"><way id=' >"$WORK/garbage.osm"
expect_error "malformed XML" "$LANEMAP" generate "$WORK/garbage.osm" -o out/map.sqlite
check_no_output "malformed XML"
head -c 100 "$SRC/samples/town.osm" >"$WORK/cut.osm"
expect_error "truncated XML" "$LANEMAP" generate "$WORK/cut.osm" -o out/map.sqlite
check_no_output "truncated XML"
expect_error "output directory missing" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/nodir/map.sqlite"
expect_error "input is a directory" "$LANEMAP" generate "$WORK" -o out/map.sqlite

# Ways whose nodes are missing: a counted warning, never a crash.
cat >"$WORK/missing_nodes.osm" <<'OSM'
<?xml version='1.0' encoding='UTF-8'?>
<osm version='0.6'>
  <node id='1' lat='47.0' lon='9.0'/>
  <node id='2' lat='47.001' lon='9.0'/>
  <way id='10'><nd ref='1'/><nd ref='2'/><tag k='highway' v='primary'/></way>
  <way id='11'><nd ref='1'/><nd ref='99'/><tag k='highway' v='primary'/></way>
  <way id='12'><nd ref='1'/><nd ref='1'/><tag k='highway' v='primary'/></way>
  <way id='13'><nd ref='2'/><tag k='highway' v='primary'/><tag k='lanes' v='2;3'/></way>
</osm>
OSM
"$LANEMAP" generate "$WORK/missing_nodes.osm" -o out/nodes.sqlite --json >"$WORK/nodes.json" 2>"$WORK/nodes.err"
check "missing nodes: exit 0" test $? -eq 0
check "missing nodes: counted warning" grep -q '"way: missing nodes": 1' "$WORK/nodes.json"
check "degenerate ways: counted warning" grep -q '"way: degenerate geometry": 2' "$WORK/nodes.json"
check "malformed lanes: counted warning" grep -q '"lanes: malformed value": 1' "$WORK/nodes.json"
check "missing nodes: the good way is kept" test "$(sql out/nodes.sqlite "SELECT count(*) FROM roads")" -eq 1
rm -f out/nodes.sqlite

if [ -e "$DATA/osm/liechtenstein-2022-07.osm.pbf" ]; then
  head -c 1500000 "$DATA/osm/liechtenstein-2022-07.osm.pbf" >"$WORK/truncated.osm.pbf"
  expect_error "truncated PBF" "$LANEMAP" generate "$WORK/truncated.osm.pbf" -o out/map.sqlite
  check_no_output "truncated PBF"
else
  echo "SKIP (part): shared data missing for the truncated PBF check"
fi
finish
