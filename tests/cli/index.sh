# generate --index and --threads: libosmium's node-location indexes, lanemap's road_nodes and any
# thread count give the same map; a disk index's FILE is a new
# file, removed afterwards; a name that is no index, or a FILE that exists, is one error line.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
lines() { sql "$1" "SELECT group_concat(hex(geom)) FROM (SELECT geom FROM markings ORDER BY id)"; }
"$LANEMAP" generate "$SRC/samples/town.osm" -o flex.sqlite -q
for ix in sparse_mem_array sparse_file_array "sparse_file_array,$WORK/nodes.idx" road_nodes; do
  "$LANEMAP" generate "$SRC/samples/town.osm" -o other.sqlite --overwrite -q --index "$ix"
  check "--index $ix: exit 0" test $? -eq 0
  check "--index $ix: the same lines as flex_mem" test "$(lines other.sqlite)" = "$(lines flex.sqlite)"
done
check "the index file is removed afterwards" test ! -e "$WORK/nodes.idx"
# --threads: the same map on one thread as on the machine's cores (the reader's pool, the network's
# per-node and per-piece work, the empty map made first), with either in-memory index.
rows() { "$SRC/scripts/map-rows.sh" "$1"; }
for ix in flex_mem road_nodes; do
  "$LANEMAP" generate "$SRC/samples/town.osm" -o t1.sqlite --overwrite -q --threads 1 --index "$ix"
  check "--threads 1 --index $ix: the same map as the default" cmp -s <(rows t1.sqlite) <(rows flex.sqlite)
done
if [ -e "$DATA/osm/liechtenstein-2022-07.osm.pbf" ]; then
  "$LANEMAP" generate "$DATA/osm/liechtenstein-2022-07.osm.pbf" -o l1.sqlite -q --threads 1
  "$LANEMAP" generate "$DATA/osm/liechtenstein-2022-07.osm.pbf" -o l3.sqlite -q --threads 3
  check "Liechtenstein: --threads 1 and --threads 3 give the same map ($(rows l1.sqlite | wc -l) rows)" cmp -s <(rows l1.sqlite) <(rows l3.sqlite)
fi
expect_error "--threads 0" "$LANEMAP" generate "$SRC/samples/town.osm" -o out/x.sqlite --threads 0
mkdir -p out
expect_error "--index names no index" "$LANEMAP" generate "$SRC/samples/town.osm" -o out/x.sqlite --index kd_tree
touch existing.idx
expect_error "--index FILE exists" "$LANEMAP" generate "$SRC/samples/town.osm" -o out/x.sqlite --index "sparse_file_array,$WORK/existing.idx"
check "the existing file is left as it was" test -e existing.idx -a ! -s existing.idx
expect_error "--index road_nodes takes no FILE" "$LANEMAP" generate "$SRC/samples/town.osm" -o out/x.sqlite --index "road_nodes,$WORK/n.idx"
expect_error "--index FILE is the input" "$LANEMAP" generate "$SRC/samples/town.osm" -o out/x.sqlite --index "sparse_file_array,$SRC/samples/town.osm"
check "bad input: nothing written" test -z "$(ls -A out)"
finish
