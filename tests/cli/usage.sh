# The CLI's surface: help on every subcommand, clear one-line usage errors.
source "$(dirname "$0")/lib.sh"

"$LANEMAP" >/dev/null 2>&1; check "no arguments exits 1" test $? -eq 1
check "--help lists the commands" bash -c "'$LANEMAP' --help | grep -q 'generate'"
check "--version" bash -c "'$LANEMAP' --version | grep -q '^lanemap '"
for cmd in generate lanes export info validate tiles calibrate detect simulate localize evaluate import-lanelet2 compare; do
  check "$cmd --help" bash -c "'$LANEMAP' $cmd --help | grep -q '^Usage: lanemap $cmd'"
done
expect_error "unknown command" "$LANEMAP" frobnicate
expect_error "unknown option" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --frob
expect_error "missing -o" "$LANEMAP" generate "$SRC/samples/town.osm"
expect_error "bad driving side" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --driving-side middle
expect_error "bad bbox" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --bbox 1,2,3
expect_error "empty bbox" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --bbox 9,47,8,48
expect_error "calibrate: bad chessboard" "$LANEMAP" calibrate --chessboard nine --square 0.02 x.jpg -o "$WORK/c.yaml"
expect_error "calibrate: no images" "$LANEMAP" calibrate --chessboard 9x6 --square 0.02 -o "$WORK/c.yaml"
expect_error "calibrate: missing image" "$LANEMAP" calibrate --chessboard 9x6 --square 0.02 "$WORK/none.jpg" -o "$WORK/c.yaml"
expect_error "lanes without tags" "$LANEMAP" lanes
expect_error "lanes with a bad tag" "$LANEMAP" lanes --tag highway
expect_error "info on a missing map" "$LANEMAP" info "$WORK/none.sqlite"
echo "not a database" >"$WORK/text.sqlite"
expect_error "info on a text file" "$LANEMAP" info "$WORK/text.sqlite"
expect_error "export to an unknown format" "$LANEMAP" export "$WORK/text.sqlite" -o "$WORK/out.shp"
check "no output left by failed runs" test ! -e "$WORK/x.sqlite"
finish
