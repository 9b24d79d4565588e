#!/usr/bin/env bash
# lanemap under the sanitizers, every report fatal (UBSan's would otherwise print and pass).
#   bash scripts/sanitize.sh [CTEST_ARGS...]   the whole suite, ASan + UBSan, in ./build-sanitize
#                                              (e.g. bash scripts/sanitize.sh -R cli.reliability)
#   bash scripts/sanitize.sh quick             what CI runs: the libraries' unit tests and the CLI tests
#                                              of bad input, damaged maps, data loss, atomic output,
#                                              full disks and the sample town, ASan + UBSan, in
#                                              ./build-fuzz beside the fuzz targets (one compile of the
#                                              libraries for both)
#   bash scripts/sanitize.sh thread            ThreadSanitizer, halting on the first report, on the
#                                              threaded parts (the reader's decoder threads, the
#                                              parallel junction and marking steps, the store's
#                                              creation beside the read): generate and tiles of the
#                                              sample town and the shared extracts, in ./build-tsan
set -euo pipefail
cd "$(dirname "$0")/.."
MODE=${1:-full}
# Leaks: the Qt and GDAL libraries keep caches for the life of the process; lanemap's own leaks are
# what the reports name, so leak checking stays on, with those libraries' start-up allocations
# suppressed in scripts/lsan.supp. UBSan: two reports inside libosmium's own headers are suppressed
# for those headers alone (scripts/ubsan.supp); every other report halts.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp"
export LANEMAP_SANITIZED=1 # tests leave out `ulimit -v`: ASan reserves terabytes of address space

case $MODE in
quick)
  command -v clang++ >/dev/null || { echo "lanemap: error: the sanitizer run needs clang (apt-get install clang)" >&2; exit 1; }
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLANEMAP_FUZZ=ON -DBUILD_TESTING=ON -DLANEMAP_CUDA=OFF >/dev/null
  UNITS=(test_tags test_lanes test_geometry test_store test_empty_map test_network test_way_repeats test_validate test_tiles test_ridge test_icp test_gnss test_ground test_sim test_faults test_ros_messages)
  CLI="usage|reliability|damaged_map|data_loss|atomic|bad_input|full_disk|sample_town"
  cmake --build build-fuzz -j"${JOBS:-2}" --target lanemap "${UNITS[@]}"
  for u in "${UNITS[@]}"; do
    (cd build-fuzz/tests && "./$u" --gtest_brief=1 >"$u.sanitize.log" 2>&1) ||
      { tail -n 40 "build-fuzz/tests/$u.sanitize.log"; echo "lanemap: error: $u fails under the sanitizers" >&2; exit 1; }
    echo "$u: $(grep -o '[0-9]* tests\? from [0-9]* test suites\? ran' "build-fuzz/tests/$u.sanitize.log" | head -1), no sanitizer report"
  done
  ctest --test-dir build-fuzz --output-on-failure -j"${JOBS:-2}" -R "^cli\.($CLI)\$"
  ;;
thread)
  command -v clang++ >/dev/null || { echo "lanemap: error: the sanitizer run needs clang (apt-get install clang)" >&2; exit 1; }
  CC=clang CXX=clang++ cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=OFF -DLANEMAP_CUDA=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
  cmake --build build-tsan -j"${JOBS:-2}" --target lanemap
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
  DATA=${LANEMAP_DATA:-../shared/data}
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  inputs=(samples/town.osm)
  for f in osm/liechtenstein-2022-07.osm.pbf osm/monaco-2016.osm.pbf osm/baltimore.osm.pbf; do
    if [ -e "$DATA/$f" ]; then inputs+=("$DATA/$f"); else echo "skipped (shared data missing): $DATA/$f"; fi
  done
  for f in "${inputs[@]}"; do
    build-tsan/lanemap generate "$f" -o "$tmp/m.sqlite" --overwrite -q
    build-tsan/lanemap tiles "$tmp/m.sqlite" -o "$tmp/m.mbtiles" --overwrite -q
    echo "ThreadSanitizer: generate and tiles of $(basename "$f"): no report"
  done
  ;;
*)
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize-recover=signed-integer-overflow,nonnull-attribute -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
  cmake --build build-sanitize -j"${JOBS:-2}"
  ctest --test-dir build-sanitize --output-on-failure -j"${JOBS:-2}" "$@"
  ;;
esac
