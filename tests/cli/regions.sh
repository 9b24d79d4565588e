# Regions (issue 18): Liechtenstein cut in four regions with a margin (deploy/regions.sh: osmium
# extract, lanemap generate --region in GNU parallel, lanemap merge) gives the map of one run, row for
# row (scripts/map-rows.sh: every table, ids replaced by what they stand for). Merge's own rules: a
# map without a core gives only what no earlier map gave; maps made differently are refused; bad
# inputs are one error line and no output.
source "$(dirname "$0")/lib.sh"
need_data osm/liechtenstein-2022-07.osm.pbf
command -v osmium >/dev/null || skip "osmium-tool is not installed"
cd "$WORK"
IN="$DATA/osm/liechtenstein-2022-07.osm.pbf"
ROWS="$SRC/scripts/map-rows.sh"
export LANEMAP
"$SRC/deploy/regions.sh" run "$IN" merged.sqlite --grid 2x2 --margin-km 5 --jobs 2 --dir "$WORK/reg" 2>err.txt
check "deploy/regions.sh run: exit 0" test $? -eq 0
check "four regions planned, four maps made" test "$(ls reg/maps/*.sqlite | wc -l)" -eq 4
for i in 0 1 2 3; do
  check "region $i records its core" test -n "$(sql reg/maps/r$i.sqlite "SELECT value FROM meta WHERE key = 'region_core'")"
done
"$LANEMAP" generate "$IN" -o one.sqlite -q
"$ROWS" one.sqlite >one.txt
"$ROWS" merged.sqlite >merged.txt
check "the one-run map has rows" test "$(wc -l <one.txt)" -gt 10000
check "merged = one run, row for row ($(wc -l <one.txt) rows; $(diff one.txt merged.txt | grep -c '^[<>]') differ)" cmp -s one.txt merged.txt
sum=0; for i in 0 1 2 3; do sum=$((sum + $(sql reg/maps/r$i.sqlite 'SELECT count(*) FROM roads'))); done
check "the regions overlap (margins: $sum roads in the four maps), the merge keeps each once ($(sql merged.sqlite 'SELECT count(*) FROM roads'))" test "$sum" -gt "$(sql merged.sqlite 'SELECT count(*) FROM roads')"
check "merged meta: generator" test "$(sql merged.sqlite "SELECT value FROM meta WHERE key = 'generator'")" = "lanemap merge"
check "merged meta: the clip box of the input" test "$(sql merged.sqlite "SELECT value FROM meta WHERE key = 'clip_bbox'")" = "$(sql one.sqlite "SELECT value FROM meta WHERE key = 'clip_bbox'")"
check "merged meta: no region core" test -z "$(sql merged.sqlite "SELECT value FROM meta WHERE key = 'region_core'")"
counts() { "$LANEMAP" validate "$1" --json | python3 -c 'import json, sys; print(json.load(sys.stdin)["counts"])'; }
check "merged map: validate finds what it finds on the one-run map ($(counts one.sqlite))" test "$(counts merged.sqlite)" = "$(counts one.sqlite)"
"$LANEMAP" tiles merged.sqlite -o merged.mbtiles -q
check "tiles from the merged map" test "$(sql merged.mbtiles 'SELECT count(*) FROM tiles')" -gt 0

# The sample town in two regions cut one a pass of osmium extract (--batch 1): the same map.
"$SRC/deploy/regions.sh" run "$SRC/samples/town.osm" town-regions.sqlite --grid 2x1 --batch 1 --dir "$WORK/town" 2>/dev/null
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
check "the town in two regions, one extract a pass: two osmium configs" test "$(ls town/osmium-extract-*.json | wc -l)" -eq 2
check "  ... and the one-run map, row for row" cmp -s <("$ROWS" town.sqlite) <("$ROWS" town-regions.sqlite)

# Without cores: the first map's rows, once.
"$LANEMAP" merge one.sqlite one.sqlite -o twice.sqlite --json >twice.json
check "a map merged with itself: its rows once" cmp -s one.txt <("$ROWS" twice.sqlite)
check "--json: the second map's roads all already kept" grep -q "\"roads_elsewhere\": $(sql one.sqlite 'SELECT count(*) FROM roads')" twice.json

mkdir -p out
expect_error "no maps" "$LANEMAP" merge -o out/x.sqlite
expect_error "a map that is not there" "$LANEMAP" merge one.sqlite missing.sqlite -o out/x.sqlite
echo "not a map" >bad.sqlite
expect_error "a file that is no map" "$LANEMAP" merge one.sqlite bad.sqlite -o out/x.sqlite
expect_error "output exists" "$LANEMAP" merge one.sqlite -o one.txt
expect_error "output is an input" "$LANEMAP" merge one.sqlite -o one.sqlite --overwrite
"$LANEMAP" generate "$SRC/samples/town.osm" -o left.sqlite -q --driving-side left
expect_error "maps for different driving sides" "$LANEMAP" merge one.sqlite left.sqlite -o out/x.sqlite
expect_error "a region given twice (its core overlaps itself)" "$LANEMAP" merge reg/maps/r0.sqlite reg/maps/r1.sqlite reg/maps/r0.sqlite -o out/x.sqlite
LANEMAP=/bin/false "$SRC/deploy/regions.sh" run "$SRC/samples/town.osm" out/failed.sqlite --grid 2x1 >/dev/null 2>err2.txt
check "a region that fails: exit 1, the last line says so, nothing merged" test $? -eq 1 -a ! -e out/failed.sqlite
check "  ... (\"$(tail -1 err2.txt)\")" grep -q "^lanemap: error: a region's generate failed" <(tail -1 err2.txt)
expect_error "region 9 of four" "$SRC/deploy/regions.sh" region reg 9
expect_error "a grid that is no grid" "$SRC/deploy/regions.sh" plan "$IN" out/p --grid 2by2
expect_error "a batch that is no number" "$SRC/deploy/regions.sh" plan "$IN" out/p --batch 0
check "bad input: nothing written" test -z "$(ls -A out)"
check "the one-run map is unchanged by the failed merges" cmp -s one.txt <("$ROWS" one.sqlite)
finish
