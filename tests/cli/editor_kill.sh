# The editor's save under SIGKILL: every line of a map moved and saved again and again by the
# document model (editor_save_loop), killed at random moments. After each kill the map holds a whole
# number of saves: it passes integrity_check, the read-only commands open it (a killed save leaves a
# hot journal that a read-only open must get rolled back), validate reads it, the edits table and
# every line's position agree on how many saves landed.
#   bash editor_kill.sh LANEMAP DATA SRC EDITOR_SAVE_LOOP
source "$(dirname "$0")/lib.sh"
LOOP=$(realpath -m "$1")
# Monaco (5,414 lines; the sample town without the shared data): each save moves every line, as one
# undo step, so that a save takes long enough for the kills to fall inside its write.
IN="$SRC/samples/town.osm"
[ -e "$DATA/osm/monaco-2016.osm.pbf" ] && IN="$DATA/osm/monaco-2016.osm.pbf"
MAP="$WORK/map.sqlite"
"$LANEMAP" generate "$IN" -o "$MAP" -q || { fail "generate $IN"; finish; }
cp "$MAP" "$WORK/start.sqlite"
lines=$(sql "$MAP" "SELECT count(*) FROM markings")
echo "map of $(basename "$IN"): $lines lines"
STEP=0.05 # metres east per save
# Saves that landed, from the map alone: the edits rows are whole saves of every line, and every
# line's first point has moved by that many steps.
landed() { # landed MAP -> number of whole saves, or "broken: ..."
  python3 - "$1" "$WORK/start.sqlite" "$lines" "$STEP" <<'PY'
import math, sqlite3, struct, sys
m, start, lines, step = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
def firsts(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    out = {}
    for i, g in db.execute("SELECT id, geom FROM markings"):
        # SpatiaLite's blob: 0x00, byte order, srid, MBR, 0x7C, class, count, points
        e = "<" if g[1] == 1 else ">"
        cls, = struct.unpack_from(e + "i", g, 39)
        dim = {2: 2, 1002: 3, 2002: 3, 3002: 4}.get(cls)
        if dim is None:
            raise SystemExit(f"broken: marking {i} has geometry class {cls}")
        out[i] = struct.unpack_from(e + "dd", g, 47)
    return db, out
db, now = firsts(m)
edits = db.execute("SELECT count(*) FROM edits WHERE action='modify' AND object='marking'").fetchone()[0]
if edits % lines:
    raise SystemExit(f"broken: {edits} edit rows, not a multiple of {lines} lines")
saves = edits // lines
_, was = firsts(start)
worst = 0.0
for k, p in was.items():
    q = now.get(k)
    if q is None:
        raise SystemExit(f"broken: line {k} missing")
    # Metres per degree on the WGS84 ellipsoid at the line's latitude (the equator's 111,319 m times
    # cos(lat) is 0.16 % short at Monaco: 1 mm after 13 saves, which failed a correct map).
    phi = math.radians(p[1])
    w = math.sqrt(1 - 0.00669438 * math.sin(phi) ** 2)
    dx = (q[0] - p[0]) * math.pi / 180 * 6378137.0 * math.cos(phi) / w
    dy = (q[1] - p[1]) * math.pi / 180 * 6378137.0 * (1 - 0.00669438) / w ** 3
    worst = max(worst, abs(dx - saves * step), abs(dy))
# The editor moves lines east in its own transverse Mercator frame, this check in degrees: they part
# by a share of the distance moved (grid convergence and scale, 0.1 % at Monaco's edges). A save lost
# or half-written is a whole step (5 cm) off, far beyond this bound.
if worst > 0.001 + 0.002 * saves * step:
    raise SystemExit(f"broken: a line is {worst:.4f} m from where {saves} saves put it")
print(saves)
PY
}
check "the helper saves the whole map" "$LOOP" "$MAP" 1 "$STEP"
total=$(landed "$MAP")
check "one save landed whole ($total)" test "$total" = 1
kills=0
for i in $(seq 1 12); do
  "$LOOP" "$MAP" 1000 "$STEP" >"$WORK/loop.out" 2>"$WORK/loop.err" &
  pid=$!
  sleep "$((RANDOM % 3 + 1)).$((RANDOM % 10))"
  kill -KILL "$pid" 2>/dev/null && kills=$((kills + 1))
  wait "$pid" 2>/dev/null
  # Each kill happens mid-save at random: open it read-only first, as a user's next command would.
  if ! "$LANEMAP" info "$MAP" --json >"$WORK/info.json" 2>"$WORK/info.err"; then
    fail "kill $i: info cannot read the map: $(cat "$WORK/info.err")"; continue
  fi
  check "kill $i: integrity_check" test "$(sqlite3 "$MAP" 'PRAGMA integrity_check')" = ok
  "$LANEMAP" validate "$MAP" >"$WORK/val.out" 2>&1
  rc=$?
  check "kill $i: validate reads the map (rc $rc)" test "$rc" -le 1
  n=$(landed "$MAP" 2>&1)
  case $n in
    broken*) fail "kill $i: $n" ;;
    *) r=$(grep -c saved "$WORK/loop.out")
       # every save that returned is there, and at most the one the kill interrupted besides
       check "kill $i: whole saves only ($((n - total)) landed, $r returned)" test "$n" -ge $((total + r)) -a "$n" -le $((total + r + 1))
       total=$n ;;
  esac
done
echo "$kills kills, $total saves landed"
finish
