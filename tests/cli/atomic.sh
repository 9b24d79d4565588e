# Atomic output: a failed or interrupted run never damages an existing map and leaves no partial one.
source "$(dirname "$0")/lib.sh"
MAP="$WORK/map.sqlite"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" -q || { fail "generate"; finish; }
before=$(md5sum "$MAP" | cut -d' ' -f1)

echo "garbage" >"$WORK/bad.pbf"
expect_error "failing run with --overwrite" "$LANEMAP" generate "$WORK/bad.pbf" -o "$MAP" --overwrite
check "existing map unchanged after a failed run" test "$(md5sum "$MAP" | cut -d' ' -f1)" = "$before"
check "no temporary file after a failed run" test -z "$(ls -A "$WORK" | grep '\.tmp-')"

BIG="$SRC/samples/town.osm"
[ -e "$DATA/osm/liechtenstein-2022-07.osm.pbf" ] && BIG="$DATA/osm/liechtenstein-2022-07.osm.pbf"
for sig in TERM INT KILL; do
  "$LANEMAP" generate "$BIG" -o "$MAP" --overwrite -q &
  pid=$!
  sleep 0.15
  kill -s "$sig" "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  if [ "$rc" -eq 0 ]; then
    pass "SIG$sig came after the run finished: the new map is complete"
    check "new map readable" "$LANEMAP" info "$MAP" --json >/dev/null
  else
    check "SIG$sig mid-run: existing map unchanged" test "$(md5sum "$MAP" | cut -d' ' -f1)" = "$before"
    check "SIG$sig mid-run: existing map still opens" "$LANEMAP" info "$MAP" --json >/dev/null
    if [ "$sig" != KILL ]; then
      check "SIG$sig mid-run: temporary file removed" test -z "$(ls -A "$WORK" | grep '\.tmp-')"
    fi
  fi
  before=$(md5sum "$MAP" | cut -d' ' -f1)
done
# SIGKILL cannot be caught: its temporary file stays until the next run to that output clears it.
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$MAP" --overwrite -q
check "the next run clears a killed run's temporary file" test -z "$(ls -A "$WORK" | grep '\.tmp-')"

# The same for tiles: SIGKILL at several moments keeps the old tiles whole.
"$LANEMAP" generate "$BIG" -o "$WORK/big.sqlite" -q && "$LANEMAP" tiles "$WORK/big.sqlite" -o "$WORK/big.mbtiles" -q || fail "tiles of $BIG"
tb=$(md5sum "$WORK/big.mbtiles" | cut -d' ' -f1)
for delay in 0.05 0.2 0.4; do
  "$LANEMAP" tiles "$WORK/big.sqlite" -o "$WORK/big.mbtiles" --overwrite -q &
  pid=$!
  sleep "$delay"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  if [ "$rc" -eq 0 ]; then
    check "tiles finished before SIGKILL at ${delay} s: readable" test "$(sqlite3 "$WORK/big.mbtiles" 'PRAGMA integrity_check')" = ok
  else
    check "tiles SIGKILL at ${delay} s: old tiles unchanged" test "$(md5sum "$WORK/big.mbtiles" | cut -d' ' -f1)" = "$tb"
  fi
  tb=$(md5sum "$WORK/big.mbtiles" | cut -d' ' -f1)
done
"$LANEMAP" tiles "$WORK/big.sqlite" -o "$WORK/big.mbtiles" --overwrite -q
check "the next tiles run clears the killed runs' temporaries" test -z "$(ls -A "$WORK" | grep '\.big\.mbtiles\.tmp-')"

# tiles while a generate replaces its input: a reader keeps the file it opened (the rename gives the
# path a new file), so every tiles run reads one whole map, old or new.
"$LANEMAP" generate "$BIG" -o "$WORK/big.sqlite" --overwrite -q &
gen=$!
bad=0 runs=0
while kill -0 "$gen" 2>/dev/null || [ "$runs" -lt 2 ]; do
  runs=$((runs + 1))
  "$LANEMAP" tiles "$WORK/big.sqlite" -o "$WORK/race.mbtiles" --overwrite -q 2>"$WORK/race.err" || { bad=$((bad + 1)); cat "$WORK/race.err"; }
  [ "$(sqlite3 "$WORK/race.mbtiles" 'PRAGMA integrity_check')" = ok ] || bad=$((bad + 1))
  [ "$runs" -ge 50 ] && break
done
wait "$gen"
check "tiles while generate replaces its input: $runs runs, each whole" test "$bad" -eq 0 -a $? -eq 0
finish
