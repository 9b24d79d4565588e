# The tiles as a web map reads them: every tile of the pyramid decoded by @mapbox/vector-tile (the
# decoder MapLibre GL uses) under Node.js, when node and tests/js/node_modules are there (install-deps
# runs npm there); skipped otherwise.
source "$(dirname "$0")/lib.sh"
command -v node >/dev/null || skip "node is not installed"
[ -d "$SRC/tests/js/node_modules/@mapbox/vector-tile" ] || skip "tests/js/node_modules missing (npm install --prefix tests/js)"
cd "$WORK"
dump() { sqlite3 -batch -noheader "$1" "SELECT zoom_level || ' ' || tile_column || ' ' || tile_row || ' ' || hex(tile_data) FROM tiles" >"$2"; }
for src in town:"$SRC/samples/town.osm" monaco:"$DATA/osm/monaco-2016.osm.pbf"; do
  name=${src%%:*} input=${src#*:}
  [ -e "$input" ] || { echo "SKIP: $name ($input missing)"; continue; }
  "$LANEMAP" generate "$input" -o "$name.sqlite" -q
  "$LANEMAP" tiles "$name.sqlite" -o "$name.mbtiles" --json >"$name.json" || { fail "$name: tiles"; continue; }
  dump "$name.mbtiles" "$name.hex"
  node "$SRC/tests/js/decode_tiles.mjs" "$name.hex" >"$name.decoded.json" 2>"$name.node.err"
  check "$name: @mapbox/vector-tile decodes every tile" test -s "$name.decoded.json"
  check "$name: zooms 12-15, each with markings, roads and junctions as lines, lines and polygons, in place" python3 - "$name.decoded.json" "$name.json" "$(sql "$name.sqlite" "SELECT count(*) FROM junctions")" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); summary = json.load(open(sys.argv[2])); junctions = int(sys.argv[3])
assert sorted(d) == ["12", "13", "14", "15"], sorted(d)
for z, zs in d.items():
    L = zs["layers"]
    assert {"markings", "roads"} <= set(L), (z, list(L))
    if junctions: assert "junctions" in L, (z, list(L))
    assert set(L["markings"]["types"]) == {"2"} and set(L["roads"]["types"]) == {"2"}, z
    if "junctions" in L: assert set(L["junctions"]["types"]) == {"3"} and L["junctions"]["badRings"] == 0, (z, L["junctions"])
    for name, l in L.items(): assert l["outside"] == 0, (z, name, l["outside"])
    # Arrows and lane symbols: points, from zoom 14 on.
    if "symbols" in L: assert set(L["symbols"]["types"]) == {"1"} and int(z) >= 14, (z, L["symbols"])
    if "symbols" in L: assert L["symbols"]["props"] == {"marking": "string", "value": "string", "direction": "string", "bearing": "number", "length_dm": "number", "lane": "number", "road_id": "number"}, L["symbols"]["props"]
    assert L["markings"]["extent"] == (131072 if z == "15" else 4096), (z, L["markings"]["extent"])
    assert L["markings"]["props"] == {"marking": "string", "style": "string", "colour": "string", "width_cm": "number", "position": "number", "osm_way_id": "number", "road_id": "number"}, L["markings"]["props"]
    assert summary["zooms"][z]["largest_tile_bytes"] <= 500 * 1024 and summary["zooms"][z]["over_limit"] == 0, summary["zooms"][z]
symbols = summary.get("symbols", 0)
# Fewer pieces where the view is wider: the low zooms drop what is under a pixel.
assert d["12"]["layers"]["markings"]["features"] <= d["15"]["layers"]["markings"]["features"]
print({z: {n: l["features"] for n, l in zs["layers"].items()} for z, zs in d.items()}, file=sys.stderr)
PY
done
finish
