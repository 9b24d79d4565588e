# lanemap-editor without a window: --screenshot of the sample town and of the Las Vegas roads over their
# image; one-line errors for bad input.
source "$(dirname "$0")/lib.sh"
EDITOR=$(realpath -m "$1")
cd "$WORK"
export QT_QPA_PLATFORM=offscreen
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q
"$EDITOR" town.sqlite --screenshot town.png 2>/dev/null
check "town screenshot: a PNG" test "$(head -c 4 town.png | tail -c 3)" = "PNG"
"$EDITOR" town.sqlite --screenshot zoom.png --center 46.999,8.50 --zoom 19 --size 640x480 2>/dev/null
check "zoomed screenshot" test -s zoom.png
if [ -e "$DATA/imagery/las-vegas/roads.geojson" ]; then
  "$LANEMAP" generate "$DATA/imagery/las-vegas/roads.geojson" -o lv.sqlite -q --field lane_number=lanes \
    --field 'road_type=highway:5=residential,3=secondary,4=tertiary' --field 'one_way_ty=oneway:1=yes,2=no' --tag highway=residential
  check "generate from GeoJSON: markings" test "$(sql lv.sqlite 'SELECT count(*) FROM markings')" -gt 20
  "$EDITOR" lv.sqlite --imagery "$DATA/imagery/las-vegas/road_mask_input.tif" --screenshot lv.png 2>/dev/null
  check "Las Vegas screenshot over the imagery" test "$(stat -c %s lv.png)" -gt 100000
fi
expect_error "missing map" "$EDITOR" none.sqlite --screenshot x.png
expect_error "bad imagery" "$EDITOR" town.sqlite --imagery town.sqlite --screenshot x.png
expect_error "bad zoom" "$EDITOR" town.sqlite --zoom 99 --screenshot x.png
check "no screenshot left by the errors" test ! -e x.png
finish
