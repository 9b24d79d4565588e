#!/usr/bin/env bash
# Rebuilds what samples/ derives from the sample town: samples/town.osm from make_town.py, and
# samples/town.geojson (roads and markings) from the map lanemap generates. tests/cli/sample_derived.sh
# checks that the committed files are current.
set -euo pipefail
cd "$(dirname "$0")/.."
LANEMAP=${LANEMAP:-build/lanemap}
python3 samples/make_town.py
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$LANEMAP" generate samples/town.osm -o "$tmp/town.sqlite" -q
"$LANEMAP" export "$tmp/town.sqlite" -o samples/town.geojson --roads --overwrite
