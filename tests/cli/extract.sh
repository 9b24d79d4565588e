# Generates a map from one extract and checks it: GDAL layers, valid geometry, lanes+1 markings per
# road, markings inside the bounds, atomic refusal to overwrite. ARG: path under DATA, or samples/...
source "$(dirname "$0")/lib.sh"
rel=$1
case "$rel" in
  samples/*) INPUT="$SRC/$rel" ;;
  *) need_data "$rel"; INPUT="$DATA/$rel" ;;
esac
MAP="$WORK/map.sqlite"

"$LANEMAP" generate "$INPUT" -o "$MAP" --json >"$WORK/summary.json" 2>"$WORK/err.txt"
rc=$?
check "generate exits 0" test $rc -eq 0
[ $rc -eq 0 ] || { cat "$WORK/err.txt"; finish; }
cat "$WORK/summary.json"

layers=$(ogrinfo -ro -q "$MAP" 2>&1)
check "ogrinfo lists roads" grep -q "roads (Line String)" <<<"$layers"
check "ogrinfo lists markings" grep -q "markings (Line String)" <<<"$layers"
ogr2ogr -f GeoJSON "$WORK/markings.geojson" "$MAP" markings 2>"$WORK/ogr.err"
check "ogr2ogr -f GeoJSON works" test -s "$WORK/markings.geojson"
check "ogr2ogr without warnings ($(head -c 200 "$WORK/ogr.err"))" test ! -s "$WORK/ogr.err"
ogr2ogr -f GeoJSON "$WORK/roads.geojson" "$MAP" roads 2>"$WORK/ogr.err"
check "ogr2ogr roads without warnings ($(head -c 200 "$WORK/ogr.err"))" test ! -s "$WORK/ogr.err"

roads=$(sql "$MAP" "SELECT count(*) FROM roads")
markings=$(sql "$MAP" "SELECT count(*) FROM markings")
echo "roads=$roads markings=$markings"
check "some roads" test "$roads" -gt 0
check "every marking geometry valid" test "$(sql "$MAP" "SELECT count(*) FROM markings WHERE ST_IsValid(geom) = 1")" -eq "$markings"
check "every road geometry valid" test "$(sql "$MAP" "SELECT count(*) FROM roads WHERE ST_IsValid(geom) = 1")" -eq "$roads"
check "SRID 4326 throughout" test "$(sql "$MAP" "SELECT count(*) FROM markings WHERE ST_SRID(geom) = 4326")" -eq "$markings"
bad=$(sql "$MAP" "SELECT count(*) FROM roads r WHERE r.junction_id IS NULL AND (
                  (SELECT count(*) FROM markings m WHERE m.road_id = r.id) != r.lane_count + 1
                  OR (SELECT count(DISTINCT position) FROM markings m WHERE m.road_id = r.id) != r.lane_count + 1
                  OR (SELECT max(position) FROM markings m WHERE m.road_id = r.id) != r.lane_count)")
check "every road outside a junction carries lanes+1 markings at positions 0..lanes ($bad wrong)" test "$bad" -eq 0
inside=$(sql "$MAP" "SELECT count(*) FROM roads WHERE junction_id IS NOT NULL")
check "roads inside junctions ($inside) carry no markings" test "$(sql "$MAP" "SELECT count(*) FROM markings m JOIN roads r ON r.id = m.road_id WHERE r.junction_id IS NOT NULL")" -eq 0
check "every junction id exists" test "$(sql "$MAP" "SELECT count(*) FROM roads WHERE junction_id IS NOT NULL AND junction_id NOT IN (SELECT id FROM junctions)")" -eq 0
check "junction polygons valid" test "$(sql "$MAP" "SELECT count(*) FROM junctions WHERE ST_IsValid(geom) = 0")" -eq 0
check "marking kinds are middle|border" test "$(sql "$MAP" "SELECT count(*) FROM markings WHERE marking NOT IN ('middle','border')")" -eq 0
check "outermost lines are borders" test "$(sql "$MAP" "SELECT count(*) FROM markings m JOIN roads r ON r.id = m.road_id
      WHERE (m.position = 0 OR m.position = r.lane_count) != (m.marking = 'border')")" -eq 0

bbox=$(sql "$MAP" "SELECT value FROM meta WHERE key = 'clip_bbox'")
if [ -n "$bbox" ]; then
  IFS=, read -r x0 y0 x1 y1 <<<"$bbox"
  outside=$(sql "$MAP" "SELECT count(*) FROM markings WHERE MbrMinX(geom) < $x0 OR MbrMinY(geom) < $y0 OR MbrMaxX(geom) > $x1 OR MbrMaxY(geom) > $y1")
  check "markings lie within the bounds $bbox ($outside outside)" test "$outside" -eq 0
else
  fail "no clip_bbox in meta"
fi
for key in schema_version source_file source_timestamp driving_side generator_version created_at attribution; do
  check "meta has $key" test -n "$(sql "$MAP" "SELECT value FROM meta WHERE key = '$key'")"
done
check "attribution" test "$(sql "$MAP" "SELECT value FROM meta WHERE key = 'attribution'")" = "© OpenStreetMap contributors"

# Validation: findings are printed; no error-level finding is allowed (exit 0), on every extract.
status=0
"$LANEMAP" validate "$MAP" >"$WORK/validate.txt" || status=$?
cat "$WORK/validate.txt"
check "validate: no error finding (exit $status: $(tail -1 "$WORK/validate.txt"))" test "$status" -eq 0

sum_before=$(md5sum "$MAP" | cut -d' ' -f1)
expect_error "second run without --overwrite fails" "$LANEMAP" generate "$INPUT" -o "$MAP"
check "existing map untouched" test "$(md5sum "$MAP" | cut -d' ' -f1)" = "$sum_before"
check "no temporary file left" test -z "$(ls -A "$WORK" | grep '\.tmp-')"
"$LANEMAP" generate "$INPUT" -o "$MAP" --overwrite -q
check "--overwrite replaces it" test $? -eq 0
check "info reads it" bash -c "'$LANEMAP' info '$MAP' --json | grep -q '\"markings\": $markings'"
finish
