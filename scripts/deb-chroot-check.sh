#!/usr/bin/env bash
# The .deb on a fresh Debian 12: debootstrap a minimal bookworm into a folder, `apt-get install` the
# package built by cpack there (its dependencies from Debian's archive), and run lanemap's sample loop,
# an export, tiles, an editor screenshot and the manual pages inside it. Needs root, debootstrap and
# the network to deb.debian.org; about 2 minutes and 170 MB of packages (2026-12-17: 312 packages).
#   bash scripts/deb-chroot-check.sh [BUILD_DIR] [CHROOT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
ROOT=${2:-$(mktemp -d /tmp/lanemap-chroot.XXXXXX)}
[ "$(id -u)" -eq 0 ] || { echo "lanemap: error: the chroot check needs root" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "lanemap: error: debootstrap is not installed (apt-get install debootstrap)" >&2; exit 1; }
PKG=$(mktemp -d)
trap 'umount "$ROOT/proc" 2>/dev/null || true; rm -rf "$PKG"' EXIT
cpack --config "$BUILD/CPackConfig.cmake" -B "$PKG" >/dev/null 2>&1
DEB=$(ls "$PKG"/lanemap_*.deb)
[ -x "$ROOT/bin/bash" ] || debootstrap --variant=minbase bookworm "$ROOT" http://deb.debian.org/debian >/dev/null
cp "$DEB" "$ROOT/tmp/" && cp samples/town.osm "$ROOT/tmp/sample-town.osm" && cp /etc/resolv.conf "$ROOT/etc/resolv.conf"
mount -t proc proc "$ROOT/proc"
chroot "$ROOT" /bin/bash -ec "
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq /tmp/$(basename "$DEB") >/dev/null
  cd /tmp && rm -rf run && mkdir run && cd run
  lanemap generate ../sample-town.osm -o town.sqlite -q
  lanemap simulate town.sqlite -o log --frames 60 --seed 1 -q
  lanemap localize town.sqlite --log log -o trajectory.csv -q
  lanemap evaluate trajectory.csv --truth log/ground_truth.csv --json | grep -q '\"frames\": 60'
  lanemap export town.sqlite -o town.osm -q && lanemap tiles town.sqlite -o town.mbtiles -q
  QT_QPA_PLATFORM=offscreen lanemap-editor town.sqlite --screenshot shot.png 2>/dev/null && test -s shot.png
  test -e /usr/share/man/man1/lanemap-generate.1.gz
  echo \"lanemap: the package installs and runs on a fresh Debian 12 (\$(dpkg-query -W -f='\${Version}' lanemap))\""
