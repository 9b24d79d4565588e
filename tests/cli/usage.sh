# The CLI's surface: help on every subcommand, clear one-line usage errors.
source "$(dirname "$0")/lib.sh"

"$LANEMAP" >/dev/null 2>&1; check "no arguments exits 1" test $? -eq 1
check "--help lists the commands" bash -c "'$LANEMAP' --help | grep -q 'generate'"
check "--version" bash -c "'$LANEMAP' --version | grep -q '^lanemap '"
for cmd in generate lanes export info validate tiles calibrate detect simulate localize evaluate import-lanelet2 compare; do
  check "$cmd --help" bash -c "'$LANEMAP' $cmd --help | grep -q '^Usage: lanemap $cmd'"
done
expect_error "unknown command" "$LANEMAP" frobnicate
expect_error "unknown option" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --frob
expect_error "missing -o" "$LANEMAP" generate "$SRC/samples/town.osm"
expect_error "bad driving side" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --driving-side middle
expect_error "bad bbox" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --bbox 1,2,3
expect_error "empty bbox" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/x.sqlite" --bbox 9,47,8,48
expect_error "calibrate: bad chessboard" "$LANEMAP" calibrate --chessboard nine --square 0.02 x.jpg -o "$WORK/c.yaml"
expect_error "calibrate: no images" "$LANEMAP" calibrate --chessboard 9x6 --square 0.02 -o "$WORK/c.yaml"
expect_error "calibrate: missing image" "$LANEMAP" calibrate --chessboard 9x6 --square 0.02 "$WORK/none.jpg" -o "$WORK/c.yaml"
expect_error "lanes without tags" "$LANEMAP" lanes
expect_error "lanes with a bad tag" "$LANEMAP" lanes --tag highway
expect_error "info on a missing map" "$LANEMAP" info "$WORK/none.sqlite"
echo "not a database" >"$WORK/text.sqlite"
expect_error "info on a text file" "$LANEMAP" info "$WORK/text.sqlite"
expect_error "export to an unknown format" "$LANEMAP" export "$WORK/text.sqlite" -o "$WORK/out.shp"
# GDAL and OpenCV's image codecs (with the 140 libraries they pull in) are opened by the commands that
# read or write a GeoPackage, a vector file or an image, not by every start (about 0.1 s a run).
check "--help loads neither GDAL nor OpenCV's image codecs" bash -c "! LD_DEBUG=libs '$LANEMAP' --help 2>&1 >/dev/null | grep -E 'calling (init|fini): .*lib(gdal|opencv_imgcodecs)\\.so'"
check "generate to SpatiaLite loads neither" bash -c "! LD_DEBUG=libs '$LANEMAP' generate '$SRC/samples/town.osm' -o '$WORK/lazy.sqlite' -q 2>&1 >/dev/null | grep -E 'calling (init|fini): .*lib(gdal|opencv_imgcodecs)\\.so'"
check "... and the map is made" test -s "$WORK/lazy.sqlite"
# (the check sees them where they are loaded: a GeoPackage written)
check "generate to a GeoPackage loads GDAL" bash -c "LD_DEBUG=libs '$LANEMAP' generate '$SRC/samples/town.osm' -o '$WORK/lazy.gpkg' -q 2>&1 >/dev/null | grep -qE 'calling (init|fini): .*libgdal\\.so' && test -s '$WORK/lazy.gpkg'"
rm -f "$WORK/lazy.sqlite" "$WORK/lazy.gpkg"
# Where they cannot be loaded (a broken install: empty files of their names first on the search path),
# the commands that need them say so in one line and leave nothing; the others run.
mkdir -p "$WORK/broken"
: >"$WORK/broken/libgdal.so.32"
: >"$WORK/broken/libopencv_imgcodecs.so.406"
expect_error "GeoPackage without a loadable GDAL" env LD_LIBRARY_PATH="$WORK/broken" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/lazy.gpkg" -q
check "... names the library" grep -q "cannot load libgdal" "$WORK/err.txt"
check "... and leaves no GeoPackage" test ! -e "$WORK/lazy.gpkg"
python3 -c "
import struct, zlib
row = b'\\x00' + bytes(8)
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
open('$WORK/grey.png', 'wb').write(b'\\x89PNG\\r\\n\\x1a\\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 8, 8, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(row * 8)) + chunk(b'IEND', b''))"
check "a grey PNG for the detector" "$LANEMAP" detect "$WORK/grey.png" -o "$WORK/grey.csv"
expect_error "an image without loadable codecs" env LD_LIBRARY_PATH="$WORK/broken" "$LANEMAP" detect "$WORK/grey.png" -o "$WORK/lazy.csv"
check "... names the library" grep -q "cannot load libopencv_imgcodecs" "$WORK/err.txt"
check "... and leaves no points" test ! -e "$WORK/lazy.csv"
check "generate to SpatiaLite still runs" env LD_LIBRARY_PATH="$WORK/broken" "$LANEMAP" generate "$SRC/samples/town.osm" -o "$WORK/lazy.sqlite" -q
rm -rf "$WORK/broken" "$WORK/lazy.sqlite"
# ROS's bag reader is a plugin import-rosbag opens (liblanemap_rosbag.so beside the binary, or in
# LIBDIR/lanemap installed): no start loads ROS's libraries; a binary without the plugin, or with a
# broken one, says so in one line.
check "--help loads no ROS library" bash -c "! LD_DEBUG=libs '$LANEMAP' --help 2>&1 >/dev/null | grep -E 'calling init: .*lib(rosbag_storage|roscpp_serialization|rostime)'"
if [ -e "$(dirname "$LANEMAP")/liblanemap_rosbag.so" ]; then
  mkdir -p "$WORK/alone"
  cp "$LANEMAP" "$WORK/alone/lanemap"
  : >"$WORK/alone/x.bag"
  "$LANEMAP" import-kitti "$DATA/kitti/2011_09_26/2011_09_26_drive_0001_sync" -o "$WORK/alone/klog" -q 2>/dev/null
  if [ -f "$WORK/alone/klog/camera.yaml" ]; then
    expect_error "import-rosbag without its plugin" "$WORK/alone/lanemap" import-rosbag "$WORK/alone/x.bag" -o "$WORK/alone/out" --image-topic a --navsat-topic b --camera "$WORK/alone/klog/camera.yaml"
    check "... names the plugin" grep -q "liblanemap_rosbag.so is neither beside" "$WORK/err.txt"
    : >"$WORK/alone/liblanemap_rosbag.so"
    expect_error "import-rosbag with a broken plugin" "$WORK/alone/lanemap" import-rosbag "$WORK/alone/x.bag" -o "$WORK/alone/out" --image-topic a --navsat-topic b --camera "$WORK/alone/klog/camera.yaml"
    check "... names it" grep -q "cannot load .*liblanemap_rosbag.so" "$WORK/err.txt"
    check "... and no log left" test ! -e "$WORK/alone/out"
  fi
  rm -rf "$WORK/alone"
fi
check "no output left by failed runs" test ! -e "$WORK/x.sqlite"
finish
