# An output never destroys an input, whatever --overwrite says: a command whose output is its own
# input (by any spelling: the same path, a link, "./x"), or a directory that holds files lanemap did
# not write, is refused with one error line and every file stays as it was. Replaced files keep their
# permissions; a killed run's temporary files are cleared by the next run; an interrupted simulate
# leaves no temporary directory.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q || { fail "generate"; finish; }
"$LANEMAP" simulate town.sqlite -o log --frames 3 -q || { fail "simulate"; finish; }
"$LANEMAP" localize town.sqlite --log log -o traj.csv -q || { fail "localize"; finish; }
cp log/image_02/data/0000000000.png frame.png
ln -s town.sqlite link.sqlite
ln -s town.sqlite link.geojson
sums() { find . -type f -not -name out.txt -not -name err.txt -print0 | sort -z | xargs -0 md5sum; }
before=$(sums)
unchanged() { test "$(sums)" = "$before"; }

# Every command, its output pointing at one of its inputs.
expect_error "simulate MAP -o MAP --overwrite" "$LANEMAP" simulate town.sqlite -o town.sqlite --overwrite --frames 2 -q
expect_error "simulate MAP -o LINK-TO-MAP --overwrite" "$LANEMAP" simulate town.sqlite -o link.sqlite --overwrite --frames 2 -q
expect_error "tiles MAP -o MAP --overwrite" "$LANEMAP" tiles town.sqlite -o town.sqlite --overwrite -q
expect_error "tiles MAP -o ./MAP (another spelling)" "$LANEMAP" tiles town.sqlite -o ./town.sqlite --overwrite -q
expect_error "export MAP -o LINK-TO-MAP" "$LANEMAP" export town.sqlite -o link.geojson --overwrite -q
expect_error "localize -o MAP" "$LANEMAP" localize town.sqlite --log log -o town.sqlite --overwrite -q
expect_error "localize -o LOGDIR/ground_truth.csv" "$LANEMAP" localize town.sqlite --log log -o log/ground_truth.csv --overwrite -q
expect_error "localize -o LOGDIR/camera.yaml" "$LANEMAP" localize town.sqlite --log log -o log/camera.yaml --overwrite -q
expect_error "evaluate --plot TRUTH" "$LANEMAP" evaluate traj.csv --truth log/ground_truth.csv --plot log/ground_truth.csv --overwrite
expect_error "evaluate --plot TRAJ" "$LANEMAP" evaluate traj.csv --truth log/ground_truth.csv --plot traj.csv --overwrite
expect_error "detect -o IMAGE" "$LANEMAP" detect frame.png -o frame.png --overwrite -q
expect_error "detect --overlay IMAGE" "$LANEMAP" detect frame.png -o new.csv --overlay frame.png --overwrite -q
expect_error "detect --mask = --overlay" "$LANEMAP" detect frame.png -o new.csv --overlay o.png --mask o.png -q
expect_error "detect --calib CAM -o CAM" "$LANEMAP" detect frame.png --calib log/camera.yaml -o log/camera.yaml --overwrite -q
expect_error "calibrate --ground FRAME -o CAM (its --calib)" "$LANEMAP" calibrate --ground frame.png --lane-width 3.5 --calib log/camera.yaml -o log/camera.yaml --overwrite -q
expect_error "calibrate --chessboard -o IMAGE" "$LANEMAP" calibrate --chessboard 9x6 --square 0.025 frame.png -o frame.png --overwrite -q
expect_error "import-lanelet2 IN -o IN" "$LANEMAP" import-lanelet2 "$SRC/samples/town.osm" -o "$SRC/samples/town.osm" --overwrite -q
expect_error "generate IN -o IN" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$SRC/samples/town.osm" --overwrite -q
check "every input unchanged" unchanged

# Directories: simulate replaces only a log that lanemap wrote.
mkdir -p mine && echo "precious" >mine/notes.txt
expect_error "simulate -o DIR-WITH-OTHER-FILES --overwrite" "$LANEMAP" simulate town.sqlite -o mine --overwrite --frames 2 -q
check "the folder's file is still there" grep -q precious mine/notes.txt
echo "precious" >log/notes.txt
expect_error "simulate -o LOG-WITH-A-STRANGER --overwrite" "$LANEMAP" simulate town.sqlite -o log --overwrite --frames 2 -q
check "the stranger in the log is still there" grep -q precious log/notes.txt
rm log/notes.txt
before=$(sums)
expect_error "simulate -o . --overwrite (the folder holding the map)" "$LANEMAP" simulate town.sqlite -o . --overwrite --frames 2 -q
check "simulate -o . deleted nothing" unchanged
mkdir -p holder && cp town.sqlite holder/map.sqlite
expect_error "simulate holder/MAP -o holder --overwrite" "$LANEMAP" simulate holder/map.sqlite -o holder --overwrite --frames 2 -q
check "the map in the output folder is still there" test -s holder/map.sqlite
"$LANEMAP" simulate town.sqlite -o log --overwrite --frames 2 -q
check "simulate --overwrite replaces a log lanemap wrote" test "$(ls log/image_02/data | wc -l)" -eq 2
check "the log says what wrote it" grep -q '"lanemap simulate"' log/lanemap-log.json
mkdir -p empty
"$LANEMAP" simulate town.sqlite -o empty --overwrite --frames 2 -q
check "simulate --overwrite fills an empty folder" test "$(ls empty/image_02/data | wc -l)" -eq 2

# A detect whose overlay cannot be written leaves no CSV.
expect_error "detect with the overlay's folder missing" "$LANEMAP" detect frame.png -o alone.csv --overlay nowhere/o.png -q
check "no CSV left behind" test ! -e alone.csv

# Permissions survive --overwrite.
cp town.sqlite private.sqlite && chmod 600 private.sqlite
"$LANEMAP" generate "$SRC/samples/town.osm" -o private.sqlite --overwrite -q
check "a mode-600 map stays mode 600" test "$(stat -c %a private.sqlite)" = 600
"$LANEMAP" tiles town.sqlite -o t.mbtiles -q && chmod 640 t.mbtiles
"$LANEMAP" tiles town.sqlite -o t.mbtiles --overwrite -q
check "a mode-640 tile file stays mode 640" test "$(stat -c %a t.mbtiles)" = 640

# A symlink as the output is replaced, the file it points to is not written through.
echo "elsewhere" >target.txt && ln -s target.txt out-link.geojson
"$LANEMAP" export town.sqlite -o out-link.geojson --overwrite -q
check "export over a symlink replaces the link" test ! -L out-link.geojson
check "the link's target is untouched" grep -q elsewhere target.txt

# Stale temporaries of killed runs (a PID that no longer runs) go with the next run; others stay.
sh -c 'exit 0' & dead=$!; wait $dead
touch ".town.mbtiles.tmp-$dead" ".town.mbtiles.tmp-$dead-journal" ".town.mbtiles.tmp-$$" ".town.mbtiles.tmpfoo"
"$LANEMAP" tiles town.sqlite -o town.mbtiles -q
check "a dead run's temporaries are cleared" test ! -e ".town.mbtiles.tmp-$dead" -a ! -e ".town.mbtiles.tmp-$dead-journal"
check "a live process's temporary and other names stay" test -e ".town.mbtiles.tmp-$$" -a -e ".town.mbtiles.tmpfoo"
mkdir -p ".log2.tmp-$dead/image_02"
"$LANEMAP" simulate town.sqlite -o log2 --frames 2 -q
check "a dead simulate's temporary directory is cleared" test ! -e ".log2.tmp-$dead"

# SIGINT during simulate: exit 130, no temporary directory, no log.
"$LANEMAP" simulate town.sqlite -o log3 --frames 2000 -q &
pid=$!
for _ in $(seq 50); do [ -n "$(ls -d .log3.tmp-* 2>/dev/null)" ] && break; sleep 0.1; done
sleep 0.3
kill -INT "$pid"
wait "$pid"
rc=$?
check "SIGINT: simulate exits 130 (rc=$rc)" test "$rc" -eq 130
check "SIGINT: no temporary directory left" test -z "$(ls -d .log3.tmp-* 2>/dev/null)"
check "SIGINT: no log left" test ! -e log3
finish
