# A map with damaged geometry blobs (a bad disk, a bad copy, a tool that wrote it wrongly): random bytes,
# truncations, huge or non-finite coordinates and impossible counts in a few rows of markings, roads or
# junctions (tests/cli/damage_map.py, seeded). Every command that reads the map ends within its time
# with exit 0 or a one-line error, never a crash or a hang: the blobs are read and checked by lanemap
# (schema/src/wkb.cpp), not walked by SpatiaLite, and the grids walk segments instead of filling their
# bounding boxes. Before the fix: SIGSEGV in gaiaToWkb under Store::for_each_marking, and hangs.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q || { fail "generate"; finish; }
SEEDS=${LANEMAP_DAMAGE_SEEDS:-25}
# A hang is a run past the limit. Under the sanitizers (scripts/sanitize.sh sets LANEMAP_SANITIZED)
# lanemap runs 4-5 times slower: a compare along a 5,000 km damaged segment takes 7 s in a release
# build and 32 s under ASan, so the limit grows with it.
LIMIT=30
[ -n "${LANEMAP_SANITIZED:-}" ] && LIMIT=150
bad=0 runs=0
for seed in $(seq 1 "$SEEDS"); do
  python3 "$SRC/tests/cli/damage_map.py" town.sqlite m.sqlite "$seed" || { fail "damage seed $seed"; continue; }
  for cmd in "validate m.sqlite" "tiles m.sqlite -o m.mbtiles --overwrite -q" "export m.sqlite -o m.geojson --overwrite -q" \
             "compare m.sqlite town.sqlite" "simulate m.sqlite -o mlog --frames 3 --overwrite -q" "info m.sqlite"; do
    runs=$((runs + 1))
    # shellcheck disable=SC2086
    timeout "$LIMIT" "$LANEMAP" $cmd >/dev/null 2>err.txt
    rc=$?
    lines=$(wc -l <err.txt)
    if [ "$rc" -ge 124 ] || { [ "$rc" -ne 0 ] && [ "$lines" -gt 1 ]; } || { [ "$rc" -eq 1 ] && [ "$lines" -eq 1 ] && ! grep -q '^lanemap: error: ' err.txt; }; then
      bad=$((bad + 1)); echo "seed $seed: lanemap $cmd: rc=$rc $(head -c 200 err.txt)"
    fi
  done
done
check "$runs runs on $SEEDS damaged maps: no crash, no hang, errors on one line" test "$bad" -eq 0
"$LANEMAP" simulate town.sqlite -o log --frames 20 -q || fail "simulate"
lbad=0
for seed in 3 7 11 19; do
  python3 "$SRC/tests/cli/damage_map.py" town.sqlite m.sqlite "$seed"
  timeout 60 "$LANEMAP" localize m.sqlite --log log -o t.csv --overwrite -q >/dev/null 2>err.txt
  rc=$?
  if [ "$rc" -gt 1 ] || { [ "$rc" -eq 1 ] && [ "$(wc -l <err.txt)" -ne 1 ]; }; then lbad=$((lbad + 1)); echo "localize, seed $seed: rc=$rc $(head -c 200 err.txt)"; fi
done
check "localize on damaged maps: a warning per bad tile or one error line, no crash" test "$lbad" -eq 0
finish
