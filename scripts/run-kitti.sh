#!/usr/bin/env bash
# The localizer on a real drive: KITTI raw 2011_09_26_drive_0001 (108 frames, 107 m in Karlsruhe)
# against the lane map generated from the 2015 OSM of its streets, judged against the RTK truth.
# Needs ../shared/data (see its README). Outputs go to ./kitti-run/.
#   bash scripts/run-kitti.sh [BUILD_DIR] [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
DATA=${2:-../shared/data}
L="$BUILD/lanemap"
OUT=kitti-run
KD="$DATA/kitti/2011_09_26"
[ -d "$KD/2011_09_26_drive_0001_sync" ] || { echo "lanemap: error: the KITTI drive is not in $KD (see ../shared/data/README.md)" >&2; exit 1; }
mkdir -p "$OUT"
"$L" generate "$DATA/osm/karlsruhe-kitti-0001-2015.osm" -o "$OUT/karlsruhe.sqlite" --overwrite -q
"$L" import-kitti "$KD/2011_09_26_drive_0001_sync" -o "$OUT/log" --map "$OUT/karlsruhe.sqlite" --overwrite
"$L" localize "$OUT/karlsruhe.sqlite" --log "$OUT/log" -o "$OUT/trajectory.csv" --overwrite
"$L" evaluate "$OUT/trajectory.csv" --truth "$OUT/log/ground_truth.csv" --map "$OUT/karlsruhe.sqlite" --log "$OUT/log" \
  --plot "$OUT/errors.png" --overwrite
echo "map: $OUT/karlsruhe.sqlite (© OpenStreetMap contributors); drive: KITTI raw (Geiger et al. 2013, CC BY-NC-SA 3.0)"
