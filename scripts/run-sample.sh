#!/usr/bin/env bash
# The main job on the bundled sample town: generate the lane map, simulate a 300-frame drive on it,
# localize the drive against the map, and evaluate against the truth. Outputs go to ./sample-run/.
#   bash scripts/run-sample.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
L="$BUILD/lanemap"
OUT=sample-run
mkdir -p "$OUT"
"$L" generate samples/town.osm -o "$OUT/town.sqlite" --overwrite -q
"$L" info "$OUT/town.sqlite" | head -3
"$L" simulate "$OUT/town.sqlite" -o "$OUT/log" --frames 300 --seed 1 --overwrite
"$L" localize "$OUT/town.sqlite" --log "$OUT/log" -o "$OUT/trajectory.csv" --overwrite
"$L" evaluate "$OUT/trajectory.csv" --truth "$OUT/log/ground_truth.csv" --plot "$OUT/errors.png" --overwrite
echo "map: $OUT/town.sqlite (© OpenStreetMap contributors for OSM-derived maps; the sample town is our own)"
