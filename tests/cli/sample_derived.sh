# The committed samples/town.geojson is what the current generator makes of samples/town.osm.
source "$(dirname "$0")/lib.sh"
"$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/town.sqlite" -q || { fail "generate"; finish; }
"$LANEMAP" export "$WORK/town.sqlite" -o "$WORK/town.geojson" --roads -q || { fail "export"; finish; }
if diff -q "$SRC/samples/town.geojson" "$WORK/town.geojson" >/dev/null; then
  pass "samples/town.geojson is current"
else
  fail "samples/town.geojson differs from a fresh run (refresh with scripts/derive-samples.sh)"
  diff <(tr ',' '\n' <"$SRC/samples/town.geojson") <(tr ',' '\n' <"$WORK/town.geojson") | head -20
fi
finish
