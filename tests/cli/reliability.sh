# Regression cases of the reliability issue, each a crash, hang or wrong message before its fix:
# mutated logs (absurd timestamps and OXTS fields), evaluate on non-finite headings, Lanelet2 ways
# without nodes and tags with backslashes, images whose header claims a huge size or whose data is
# cut, absurd option values, an MBTiles with an absurd zoom. Each ends within its time limit with
# exit 0 (the bad frames left out, with a warning) or one error line.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
T() { timeout 60 "$@"; } # a hang is a failure, not a stuck suite
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q || { fail "generate"; finish; }
"$LANEMAP" simulate town.sqlite -o log --frames 30 -q || { fail "simulate"; finish; }

# Logs: one bad record or timestamp is left out with a warning; a log bad throughout is one error.
mutate_log() { # NAME: a copy of log to damage
  rm -rf "$1" && cp -r log "$1" && rm -f "$1/lanemap-log.json"
}
mutate_log yaw && sed -i 's/^\(\([^ ]* \)\{22\}\)[^ ]*/\11e300/' yaw/oxts/data/0000000005.txt
T "$LANEMAP" localize town.sqlite --log yaw -o yaw.csv 2>yaw.err
check "yaw rate 1e300 on one frame: replayed, that frame left out and named ($(head -1 yaw.err))" \
  bash -c "test \$(($(wc -l <yaw.csv) - 1)) -eq 29 && grep -q '0000000005.*angular rate' yaw.err && ! grep -qi nan yaw.csv"
for ts in 1e308 -1e308 -inf 9223372036854775807; do
  mutate_log ts && sed -i "3s/.*/$ts/" ts/image_02/timestamps.txt
  T "$LANEMAP" localize town.sqlite --log ts -o ts.csv --overwrite 2>ts.err
  check "frame timestamp $ts: replayed without it" bash -c "test \$(($(wc -l <ts.csv) - 1)) -eq 29 && grep -q 'left out' ts.err"
done
mutate_log back && sed -i '10s/.*/2026-01-01 00:00:00.000000000/; 11s/.*/2026-01-01 00:00:00.050000000/' back/image_02/timestamps.txt
T "$LANEMAP" localize town.sqlite --log back -o back.csv --overwrite 2>back.err
check "timestamps that run back: those frames left out" bash -c "test \$(($(wc -l <back.csv) - 1)) -lt 30 && grep -q 'runs .* back' back.err"
mutate_log allbad && for f in allbad/oxts/data/*.txt; do sed -i 's/^[^ ]*/1e300/' "$f"; done
expect_error "every OXTS record bad: one error" T "$LANEMAP" localize town.sqlite --log allbad -o allbad.csv
check "no trajectory from a log bad throughout" test ! -e allbad.csv
"$LANEMAP" tiles town.sqlite -o town.mbtiles -q
T "$LANEMAP" localize town.mbtiles --log yaw -o yawt.csv -q
check "the same log against the tiles" test "$(($(wc -l <yawt.csv) - 1))" -eq 29

# evaluate: headings of inf or 1e300 in either file (an endless wrap_pi loop before).
"$LANEMAP" localize town.sqlite --log log -o traj.csv -q
for v in inf 1e300 nan; do
  awk -F, -v v="$v" 'BEGIN{OFS=","} NR==5{$5=v} {print}' traj.csv >bad_traj.csv
  expect_error "evaluate: trajectory heading $v" T "$LANEMAP" evaluate bad_traj.csv --truth log/ground_truth.csv
  awk -F, -v v="$v" 'BEGIN{OFS=","} NR==5{$5=v} {print}' log/ground_truth.csv >bad_truth.csv
  expect_error "evaluate: truth heading $v" T "$LANEMAP" evaluate traj.csv --truth bad_truth.csv
done

# Lanelet2: a way without nodes first (SIGSEGV before), a tag value with a backslash and a quote.
cat >ll.osm <<'OSM'
<?xml version="1.0"?>
<osm version="0.6">
  <node id="1" lat="49.0" lon="8.4"/><node id="2" lat="49.001" lon="8.4"/>
  <way id="-5"><tag k="type" v="line_thin"/><tag k="subtype" v="solid"/></way>
  <way id="7"><nd ref="1"/><nd ref="2"/><tag k="type" v="line_thin"/><tag k="subtype" v="da\shed&quot;x"/></way>
</osm>
OSM
T "$LANEMAP" import-lanelet2 ll.osm -o ll.sqlite -q
check "import-lanelet2: a way without nodes is no crash" test $? -eq 0
check "import-lanelet2: tags are valid JSON with a backslash in a value" python3 -c "
import json, sqlite3; [json.loads(t) for (t,) in sqlite3.connect('ll.sqlite').execute('SELECT tags FROM roads')]"

# Images: a small PNG whose header claims 20,000 x 20,000 px or 40,000 px wide; a PNG cut in half.
python3 - <<'PY'
import struct, zlib
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
def png(path, w, h, rows):
    raw = zlib.compress(b"\0" * (w * 3 + 1) * rows, 9)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", raw) + chunk(b"IEND", b""))
png("huge.png", 20000, 20000, 100)
png("wide.png", 40000, 10, 10)
d = open("log/image_02/data/0000000000.png", "rb").read()
open("cut.png", "wb").write(d[: len(d) // 2])
PY
expect_error "detect: a PNG header of 20,000 x 20,000 px" T "$LANEMAP" detect huge.png -o a.csv
expect_error "detect: a PNG header of 40,000 px" T "$LANEMAP" detect wide.png -o a.csv
expect_error "detect: a truncated PNG is one line" T "$LANEMAP" detect cut.png -o a.csv

# Options: absurd sizes are usage errors, not hangs or internal errors.
expect_error "calibrate --chessboard 100000x100000" T "$LANEMAP" calibrate --chessboard 100000x100000 --square 0.02 huge.png -o c.yaml
expect_error "calibrate --chessboard 2147483647x2" T "$LANEMAP" calibrate --chessboard 2147483647x2 --square 0.02 huge.png -o c.yaml
expect_error "calibrate --square inf" T "$LANEMAP" calibrate --chessboard 9x6 --square inf huge.png -o c.yaml
expect_error "simulate --frames 2147483648" T "$LANEMAP" simulate town.sqlite -o x --frames 2147483648
check "  ... says the range" grep -q "from 1 to" err.txt
expect_error "simulate --route nan,nan;nan,nan" T "$LANEMAP" simulate town.sqlite -o x --route 'nan,nan;nan,nan'
check "  ... names the point" grep -q "'nan,nan' is not LAT,LON" err.txt

# MBTiles whose maxzoom is 99 (a shift by 99 before).
cp town.mbtiles z99.mbtiles && sqlite3 z99.mbtiles "UPDATE metadata SET value = '99' WHERE name = 'maxzoom'"
expect_error "localize on MBTiles of maxzoom 99" T "$LANEMAP" localize z99.mbtiles --log log -o z.csv
# Messages: a directory given as a map, a map locked by another program's write, a too-long name,
# a camera file of the wrong shape: each one line that says what is wrong.
mkdir -p adir
expect_error "a directory as the map" T "$LANEMAP" info adir
check "  ... says it is a directory" grep -q "is a directory" err.txt
python3 - "$LANEMAP" <<'PY'
import sqlite3, subprocess, sys
db = sqlite3.connect("town.sqlite"); db.execute("BEGIN EXCLUSIVE")
p = subprocess.run([sys.argv[1], "info", "town.sqlite"], capture_output=True, text=True)
db.rollback()
open("locked.txt", "w").write(f"{p.returncode}\n{p.stderr}")
PY
check "a locked map: exit 1, 'locked', one line ($(tail -1 locked.txt))" bash -c "head -1 locked.txt | grep -qx 1 && grep -q 'is locked by another program' locked.txt && test \$(wc -l <locked.txt) -eq 2"
expect_error "an output name longer than the system allows" T "$LANEMAP" export town.sqlite -o "$(printf 'a%.0s' $(seq 300)).geojson"
printf '%%YAML:1.0\n---\ncamera_matrix: 5\n' >shape.yaml
expect_error "a camera file of the wrong shape" T "$LANEMAP" detect log/image_02/data/0000000000.png --calib shape.yaml -o s.csv
check "  ... says what a camera file needs" grep -q "3x3" err.txt

# OSM that took time out of all proportion: a way that goes back and forth over ten nodes 8,000 times
# (46 s and 760 MB before: every node a junction of 1,600 arms) and 1,600 ways drawn to one node (33 s,
# and validate of that map never ended). Now the passes again are left out with a warning naming the
# segment, and the crowded node gets a plain area flagged for review; each well within 20 s.
python3 - <<'PY'
import math
with open("zigzag.osm", "w") as f:
    f.write('<?xml version="1.0"?>\n<osm version="0.6">\n')
    for i in range(10): f.write(f'<node id="{i + 1}" lat="47.14" lon="{9.52 + i * 0.0002:.7f}"/>\n')
    f.write('<way id="1">')
    k, d = 0, 1
    for _ in range(8000):
        f.write(f'<nd ref="{k + 1}"/>')
        if not 0 <= k + d <= 9: d = -d
        k += d
    f.write('<tag k="highway" v="residential"/></way>\n</osm>\n')
with open("star.osm", "w") as f:
    f.write('<?xml version="1.0"?>\n<osm version="0.6">\n<node id="1" lat="47.14" lon="9.52"/>\n')
    for i in range(1600):
        a = 2 * math.pi * i / 1600
        f.write(f'<node id="{i + 2}" lat="{47.14 + 0.002 * math.sin(a):.7f}" lon="{9.52 + 0.003 * math.cos(a):.7f}"/>\n')
    for i in range(1600): f.write(f'<way id="{i + 1}"><nd ref="1"/><nd ref="{i + 2}"/><tag k="highway" v="residential"/></way>\n')
    f.write('</osm>\n')
PY
timeout 20 "$LANEMAP" generate zigzag.osm -o zigzag.sqlite --json >zigzag.json 2>zigzag.err
check "a way over its own segments 8,000 times: a map within 20 s (rc $?)" test -s zigzag.sqlite
check "  ... one road of 3 lines, the passes again named in a warning" bash -c "grep -q '\"way: segment twice\": 1' zigzag.json && test \$(sqlite3 zigzag.sqlite 'SELECT count(*) FROM markings') -eq 3"
timeout 20 "$LANEMAP" generate star.osm -o star.sqlite --json >star.json 2>star.err
check "1,600 ways drawn to one node: a map within 20 s (rc $?)" test -s star.sqlite
check "  ... the crowded node is a warning and a junction that needs fixing" bash -c "grep -q '\"junction: crowded node\": 1' star.json && test \"\$(sqlite3 star.sqlite 'SELECT review_status FROM junctions')\" = needs_fix"
timeout 20 "$LANEMAP" validate star.sqlite >star.val 2>&1
check "  ... validate of that map ends within 20 s (rc $?)" test $? -le 1

# Resource limits, under `ulimit -v 8 GB` (left out under ASan, which reserves terabytes of address
# space): absurd lane counts and widths are warnings, a PNG header of 100,000 x 100,000 px is one
# error line, a way of 200,000 nodes is a map (2 million: 10.8 s and 392 MB, measured by hand).
python3 - <<'PY'
import struct, zlib
with open("limits.osm", "w") as f:
    f.write('<?xml version="1.0"?>\n<osm version="0.6">\n')
    n = 200000
    for i in range(n): f.write(f'<node id="{i + 1}" lat="{47.0 + (i // 1000) * 1e-4:.7f}" lon="{9.5 + (i % 1000 if (i // 1000) % 2 == 0 else 999 - i % 1000) * 1e-4:.7f}"/>\n')
    f.write('<node id="300001" lat="46.99" lon="9.5"/><node id="300002" lat="46.99" lon="9.51"/>\n')
    f.write('<way id="1">' + "".join(f'<nd ref="{i + 1}"/>' for i in range(n)) + '<tag k="highway" v="residential"/></way>\n')
    f.write('<way id="2"><nd ref="300001"/><nd ref="300002"/><tag k="highway" v="primary"/>'
            '<tag k="lanes" v="2147483647"/><tag k="width" v="1e308"/></way>\n</osm>\n')
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
open("giant.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 2, 0, 0, 0))
                              + chunk(b"IDAT", zlib.compress(b"\0" * 1000)) + chunk(b"IEND", b""))
PY
limit() { if [ -n "${LANEMAP_SANITIZED:-}" ]; then "$@"; else (ulimit -v 8000000 && "$@"); fi; }
limit T "$LANEMAP" generate limits.osm -o limits.sqlite --json >limits.json 2>limits.err
rc=$?
check "a way of 200,000 nodes and lanes=2147483647, width=1e308: a map (rc $rc)" test "$rc" -eq 0 -a -s limits.sqlite
check "  ... the absurd values are warnings" grep -q "malformed" limits.json
expect_error "detect: a PNG header of 100,000 x 100,000 px, under 8 GB" limit T "$LANEMAP" detect giant.png -o g.csv

# Two runs writing the same map at once: each writes its own temporary and renames it, so the map is
# one of them, whole; no temporary is left.
"$LANEMAP" generate "$SRC/samples/town.osm" -o same.sqlite -q &
a=$!
"$LANEMAP" generate "$SRC/samples/town.osm" -o same.sqlite --overwrite -q 2>/dev/null &
b=$!
wait $a; ra=$?; wait $b; rb=$?
check "two generate -o SAME at once: at least one succeeds ($ra, $rb), the other fails with one line or succeeds" test "$ra" -eq 0 -o "$rb" -eq 0
check "  ... the map is whole" bash -c "test \"\$(sqlite3 same.sqlite 'PRAGMA integrity_check')\" = ok && '$LANEMAP' validate same.sqlite >/dev/null"
check "  ... no temporary left" test -z "$(ls -A | grep '^\.same\.sqlite\.tmp-')"
finish
