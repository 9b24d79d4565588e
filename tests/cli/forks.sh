# Merges, diverges and lane splits on real motorways (issue 15): Baltimore's and Monaco's merge and
# diverge areas stay short (perimeter p90 <= 80 m) and their motorway and trunk carriageways keep
# their edge lines (no stretch over 30 m without one outside a real crossing, but for the few
# layouts still left to the plain junction rule), and the maps stay valid.
source "$(dirname "$0")/lib.sh"
need_data osm/baltimore.osm.pbf
need_data osm/monaco-2016.osm.pbf

for r in baltimore monaco-2016; do
  "$LANEMAP" generate "$DATA/osm/$r.osm.pbf" -o "$WORK/$r.sqlite" --quiet --json >"$WORK/$r.json"
  check "$r: generate" [ $? -eq 0 ]
  python3 "$SRC/scripts/junction-stats.py" "$WORK/$r.sqlite" --json >"$WORK/$r.stats"
  check "$r: junction-stats" [ $? -eq 0 ]
  get() { python3 -c "import json; print(json.load(open('$WORK/$1'))['$2'])"; }
  echo "$r: $(cat "$WORK/$r.stats")"
  check "$r: merge and diverge perimeter p90 <= 80 m ($(get $r.stats perimeter_p90_m))" \
    python3 -c "import sys; sys.exit(not $(get $r.stats perimeter_p90_m) <= 80)"
  "$LANEMAP" validate "$WORK/$r.sqlite" >"$WORK/$r.validate" 2>&1
  check "$r: validate finds no error" [ $? -eq 0 ]
done
# Baltimore: 51 edge gaps before forks and lane splits, 6 after, 2 since the toll plaza's entry
# widens as a lane split; lane splits and forks are made.
check "baltimore: at most 3 motorway edge gaps over 30 m ($(get baltimore.stats edge_gaps_over_30m))" [ "$(get baltimore.stats edge_gaps_over_30m)" -le 3 ]
check "baltimore: lane splits ($(get baltimore.json lane_splits))" [ "$(get baltimore.json lane_splits)" -ge 15 ]
check "baltimore: gore noses ($(get baltimore.json gores))" [ "$(get baltimore.json gores)" -ge 80 ]
check "monaco: no motorway edge gap over 30 m" [ "$(get monaco-2016.stats edge_gaps_over_30m)" = 0 ]
finish
