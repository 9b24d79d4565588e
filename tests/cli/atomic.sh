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
finish
