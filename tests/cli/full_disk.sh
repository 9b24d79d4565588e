# Full and read-only disks: every writer, its output on a small tmpfs that is full (or mounted
# read-only), fails with one error line that names the output and says the disk is full (or cannot be
# written), exit 1, the old output unchanged and no temporary left. A map on a read-only disk still
# reads. Needs a tmpfs mount (root in a system that allows it): skipped otherwise.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
MNT="$WORK/disk"
mkdir -p "$MNT"
mount -t tmpfs -o size=1m tmpfs "$MNT" 2>/dev/null || skip "cannot mount a tmpfs here (needs root and a system that allows mounts)"
trap 'umount -l "$MNT" 2>/dev/null; rm -rf "$WORK"' EXIT
T() { timeout 120 "$@"; }

"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q || { fail "generate"; finish; }
"$LANEMAP" simulate town.sqlite -o log --frames 20 -q || { fail "simulate"; finish; }
"$LANEMAP" localize town.sqlite --log log -o traj.csv -q || { fail "localize"; finish; }
frame=$(ls log/image_02/data/* | head -1)
"$LANEMAP" export town.sqlite -o town.lanelet2.osm >/dev/null || { fail "export Lanelet2"; finish; }
LL="$WORK/town.lanelet2.osm"

# fill: the disk full but for KB kilobytes
fill() {
  rm -f "$MNT/fill"
  dd if=/dev/zero of="$MNT/fill" bs=1k 2>/dev/null
  local free=$(( $1 + 0 ))
  [ "$free" -gt 0 ] && truncate -s "-${free}K" "$MNT/fill"
  sync
}
# full_disk NAME OUTPUT COMMAND...: COMMAND writes OUTPUT (which holds "old") on the full disk.
full_disk() {
  local what=$1 out=$2; shift 2
  rm -rf "$MNT"/* "$MNT"/.[!.]* 2>/dev/null
  echo old >"$out"
  fill 0
  "$@" >"$WORK/out.txt" 2>"$WORK/err.txt"
  local rc=$?
  local lines; lines=$(wc -l <"$WORK/err.txt")
  if [ "$rc" -eq 1 ] && [ "$lines" -eq 1 ] && grep -q '^lanemap: error: ' "$WORK/err.txt" &&
     grep -qiE 'no space left on device|disk is full|disk .*full' "$WORK/err.txt"; then
    pass "$what on a full disk: $(cat "$WORK/err.txt")"
  else
    fail "$what on a full disk: rc=$rc, stderr: $(head -c 400 "$WORK/err.txt")"
  fi
  check "$what on a full disk: the old output unchanged" test "$(cat "$out" 2>/dev/null)" = old
  local left; left=$(ls -A "$MNT" | grep -v '^fill$' | grep -v "^$(basename "$out")\$")
  check "$what on a full disk: nothing else left ($left)" test -z "$left"
}
full_disk "generate" "$MNT/m.sqlite" T "$LANEMAP" generate "$SRC/samples/town.osm" -o "$MNT/m.sqlite" --overwrite -q
full_disk "tiles" "$MNT/t.mbtiles" T "$LANEMAP" tiles town.sqlite -o "$MNT/t.mbtiles" --overwrite -q
full_disk "export GeoJSON" "$MNT/x.geojson" T "$LANEMAP" export town.sqlite -o "$MNT/x.geojson" --overwrite
full_disk "export Lanelet2" "$MNT/x.lanelet2.osm" T "$LANEMAP" export town.sqlite -o "$MNT/x.lanelet2.osm" --overwrite
full_disk "export OSM" "$MNT/x.osm" T "$LANEMAP" export town.sqlite -o "$MNT/x.osm" --overwrite
full_disk "localize" "$MNT/traj.csv" T "$LANEMAP" localize town.sqlite --log log -o "$MNT/traj.csv" --overwrite -q
full_disk "detect" "$MNT/p.csv" T "$LANEMAP" detect "$frame" --calib log/camera.yaml -o "$MNT/p.csv" --overwrite
full_disk "evaluate --plot" "$MNT/e.png" T "$LANEMAP" evaluate traj.csv --truth log/ground_truth.csv --plot "$MNT/e.png" --overwrite
full_disk "import-lanelet2" "$MNT/hd.sqlite" T "$LANEMAP" import-lanelet2 "$LL" -o "$MNT/hd.sqlite" --overwrite -q
# simulate writes a log folder: the old log (a log lanemap wrote) stays as it was.
rm -rf "$MNT"/* && cp -r log "$MNT/log" && fill 0
before=$(cd "$MNT/log" && find . -type f | sort | xargs md5sum | md5sum)
T "$LANEMAP" simulate town.sqlite -o "$MNT/log" --frames 20 --overwrite -q >"$WORK/out.txt" 2>"$WORK/err.txt"
rc=$?
check "simulate on a full disk: one error line saying so (rc $rc: $(head -c 300 "$WORK/err.txt"))" \
  bash -c "test $rc -eq 1 && test \$(wc -l <'$WORK/err.txt') -eq 1 && grep -qiE 'no space left|disk is full' '$WORK/err.txt'"
check "simulate on a full disk: the old log unchanged" test "$(cd "$MNT/log" && find . -type f | sort | xargs md5sum | md5sum)" = "$before"
check "simulate on a full disk: no temporary left" test -z "$(ls -A "$MNT" | grep -v '^fill$' | grep -v '^log$')"

# A read-only disk: each writer refuses before it starts; a map there still reads.
rm -rf "$MNT"/*
cp town.sqlite "$MNT/town.sqlite"
mount -o remount,ro "$MNT" || { fail "remount read-only"; finish; }
ro() { # ro NAME COMMAND...
  local what=$1; shift
  "$@" >"$WORK/out.txt" 2>"$WORK/err.txt"
  local rc=$?
  if [ "$rc" -eq 1 ] && [ "$(wc -l <"$WORK/err.txt")" -eq 1 ] && grep -q '^lanemap: error: .*\(read-only\|cannot be written\|cannot write\)' "$WORK/err.txt"; then
    pass "$what on a read-only disk: $(cat "$WORK/err.txt")"
  else
    fail "$what on a read-only disk: rc=$rc, stderr: $(head -c 400 "$WORK/err.txt")"
  fi
}
ro "generate" T "$LANEMAP" generate "$SRC/samples/town.osm" -o "$MNT/m.sqlite" -q
ro "tiles" T "$LANEMAP" tiles town.sqlite -o "$MNT/t.mbtiles" -q
ro "export" T "$LANEMAP" export town.sqlite -o "$MNT/x.geojson"
ro "localize" T "$LANEMAP" localize town.sqlite --log log -o "$MNT/traj.csv" -q
ro "detect" T "$LANEMAP" detect "$frame" -o "$MNT/p.csv"
ro "simulate" T "$LANEMAP" simulate town.sqlite -o "$MNT/log" --frames 5 -q
check "a map on a read-only disk still reads (info)" "$LANEMAP" info "$MNT/town.sqlite" --json
check "a map on a read-only disk still reads (validate)" "$LANEMAP" validate "$MNT/town.sqlite"
T "$LANEMAP" tiles "$MNT/town.sqlite" -o "$WORK/ro.mbtiles" -q
check "tiles of a map on a read-only disk" test -s "$WORK/ro.mbtiles"
finish
