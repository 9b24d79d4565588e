# The Debian package: CPack builds lanemap_VERSION_ARCH.deb from this build, its dependencies read
# off the binaries (dpkg-shlibdeps) and all of them installable from Debian's archive (apt-get's own
# resolver, simulated), the files where Debian expects them; unpacked into a staging root, its
# lanemap runs the sample loop (generate, simulate, localize, evaluate) and its manual pages read.
source "$(dirname "$0")/lib.sh"
BUILD=$(dirname "$LANEMAP")
command -v cpack >/dev/null || skip "cpack is not installed"
command -v dpkg-deb >/dev/null || skip "dpkg-deb is not installed"
[ -e "$BUILD/CPackConfig.cmake" ] || skip "no CPackConfig.cmake in $BUILD"
cd "$WORK"
cpack --config "$BUILD/CPackConfig.cmake" -B "$WORK/pkg" >cpack.log 2>&1 || { cat cpack.log; fail "cpack"; finish; }
DEB=$(ls "$WORK"/pkg/lanemap_*.deb 2>/dev/null | head -1)
check "cpack builds lanemap_VERSION_ARCH.deb ($(basename "${DEB:-none}"))" test -s "$DEB"
[ -s "$DEB" ] || finish
DEPENDS=$(dpkg-deb -f "$DEB" Depends)
echo "  Depends: $DEPENDS"
check "its dependencies are declared (SpatiaLite, GDAL, GEOS, SQLite, zlib, OpenCV imgcodecs, Qt 6 where the editor is built)" bash -c "
  for lib in libspatialite libgdal libgeos libsqlite3 zlib1g libstdc++6 libopencv-imgcodecs; do grep -q \"\$lib\" <<<'$DEPENDS' || { echo missing \$lib; exit 1; }; done
  if [ -x '$BUILD/lanemap-editor' ]; then grep -q libqt6 <<<'$DEPENDS'; fi"
if command -v apt-get >/dev/null && ls /var/lib/apt/lists/*_Packages* >/dev/null 2>&1; then
  check "apt-get can install it with its dependencies (simulated: apt-get install -s ./$(basename "$DEB"))" bash -c "apt-get install -s -q '$DEB' >apt.log 2>&1 && grep -q '^Inst lanemap\\|lanemap is already' apt.log"
fi
dpkg-deb -c "$DEB" | awk '{print $6}' >files.txt
for f in ./usr/bin/lanemap ./usr/share/man/man1/lanemap.1.gz ./usr/share/man/man1/lanemap-generate.1.gz ./usr/share/man/man1/lanemap-localize.1.gz ./usr/share/lanemap/lanemap.mapcss; do
  check "the package holds $f" grep -qx "$f" files.txt
done
if [ -x "$BUILD/lanemap-editor" ]; then
  check "the package holds ./usr/bin/lanemap-editor and its manual page" bash -c "grep -qx ./usr/bin/lanemap-editor files.txt && grep -qx ./usr/share/man/man1/lanemap-editor.1.gz files.txt"
fi
check "a manual page for every command" test "$(grep -c '^./usr/share/man/man1/lanemap-.*\.1\.gz$' files.txt)" -ge "$("$LANEMAP" --help | grep -cE '^  [a-z]')"
# The staging root: the packaged lanemap, on the sample loop.
dpkg-deb -x "$DEB" root
L="$WORK/root/usr/bin/lanemap"
"$L" generate "$SRC/samples/town.osm" -o town.sqlite -q &&
  "$L" simulate town.sqlite -o log --frames 60 --seed 1 -q &&
  "$L" localize town.sqlite --log log -o trajectory.csv -q &&
  "$L" evaluate trajectory.csv --truth log/ground_truth.csv --json >eval.json
check "the packaged lanemap runs the sample loop (generate, simulate, localize, evaluate)" python3 -c "import json; d = json.load(open('eval.json')); assert d['frames'] == 60, d"
# GDAL and the image codecs are opened on first use: the packaged lanemap finds them too.
"$L" generate "$SRC/samples/town.osm" -o town.gpkg -q
check "the packaged lanemap writes a GeoPackage (GDAL, opened on first use)" test -s town.gpkg
"$L" detect log/image_02/data/0000000000.png -o points.csv
check "... and reads a frame (OpenCV's image codecs, opened on first use)" test -s points.csv
# ROS's bag reader is a plugin the package installs in LIBDIR/lanemap: the packaged lanemap finds it
# (a file that is no bag is then ROS's reader's error, not a missing plugin), and the package depends
# on ROS's library for it.
if [ -e "$BUILD/liblanemap_rosbag.so" ]; then
  check "the package holds the ROS bag plugin" grep -q '/lanemap/liblanemap_rosbag.so$' files.txt
  check "... and depends on ROS's bag library" grep -q librosbag-storage <<<"$DEPENDS"
  : >nobag.bag
  "$L" import-rosbag nobag.bag -o rosout --image-topic a --navsat-topic b --camera log/camera.yaml 2>rosbag.err
  check "the packaged lanemap opens its ROS bag plugin" grep -q "cannot read bag 'nobag.bag'" rosbag.err
fi
check "its manual page reads (man -l)" bash -c "man -l '$WORK/root/usr/share/man/man1/lanemap-generate.1.gz' 2>/dev/null | grep -q 'Generate lane markings' || zcat '$WORK/root/usr/share/man/man1/lanemap-generate.1.gz' | grep -q 'Generate lane markings'"
finish
