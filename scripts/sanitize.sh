#!/usr/bin/env bash
# The whole suite built with AddressSanitizer and UndefinedBehaviorSanitizer, every report fatal
# (UBSan's would otherwise print and pass), in ./build-sanitize.
#   bash scripts/sanitize.sh [CTEST_ARGS...]     e.g. bash scripts/sanitize.sh -R cli.reliability
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-sanitize -j"${JOBS:-2}"
# Leaks: the Qt and GDAL libraries keep caches for the life of the process; lanemap's own leaks are
# what the reports name, so leak checking stays on, with those libraries' start-up allocations
# suppressed in scripts/lsan.supp.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --test-dir build-sanitize --output-on-failure -j"${JOBS:-2}" "$@"
