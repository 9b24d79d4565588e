# Any format libosmium reads gives the same map: XML, PBF, bz2, gz, OPL.
source "$(dirname "$0")/lib.sh"
command -v osmium >/dev/null || skip "osmium-tool missing"
IN="$SRC/samples/town.osm"
"$LANEMAP" generate "$IN" -o "$WORK/ref.sqlite" -q || { fail "generate from .osm"; finish; }
ref=$(sql "$WORK/ref.sqlite" "SELECT count(*) || ' ' || round(sum(ST_Length(geom)), 9) FROM markings")
for ext in osm.pbf osm.bz2 osm.gz opl; do
  osmium cat "$IN" -o "$WORK/town.$ext" --overwrite 2>/dev/null || { fail "osmium cat to .$ext"; continue; }
  "$LANEMAP" generate "$WORK/town.$ext" -o "$WORK/$ext.sqlite" -q
  check "generate from .$ext" test $? -eq 0
  got=$(sql "$WORK/$ext.sqlite" "SELECT count(*) || ' ' || round(sum(ST_Length(geom)), 9) FROM markings")
  check ".$ext gives the same markings ($got vs $ref)" test "$got" = "$ref"
done
finish
