#!/usr/bin/env bash
# Installs lanemap's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped. Runs as root, or through sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ccache git python3
  libosmium2-dev libprotozero-dev zlib1g-dev libbz2-dev libexpat1-dev
  libgeographiclib-dev
  libsqlite3-dev sqlite3 libspatialite-dev libsqlite3-mod-spatialite spatialite-bin
  gdal-bin libgdal-dev
  libeigen3-dev nlohmann-json3-dev
  libgtest-dev libyaml-cpp-dev libgeos-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-calib3d-dev
  qt6-base-dev
  osmium-tool time bc parallel python3-yaml
  xvfb xdotool openbox imagemagick josm python3-qgis
  librosbag-storage-dev python3-rosbag python3-sensor-msgs python3-geometry-msgs
  clang libclang-rt-14-dev
)

# The web checks' decoder (tests/js: @mapbox/vector-tile, as package-lock.json pins it) from the npm
# registry, when npm is there; without it tests/cli/tiles_web.sh skips.
web_deps() {
  local dir; dir="$(cd "$(dirname "$0")/.." && pwd)/tests/js"
  [ -d "$dir/node_modules/@mapbox/vector-tile" ] && return 0
  command -v npm >/dev/null || { echo "lanemap: npm not found; the web tile checks will be skipped"; return 0; }
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) || echo "lanemap: warning: npm ci in tests/js failed; the web tile checks will be skipped"
}

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "lanemap: all ${#PACKAGES[@]} dependencies are installed"
  web_deps
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "lanemap: error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "lanemap: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
web_deps
