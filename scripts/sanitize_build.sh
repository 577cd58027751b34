#!/usr/bin/env bash
# Configures and builds build-san/: clang, -O1 -g, AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer on every target, libFuzzer coverage in the libraries (HILS_FUZZ=ON),
# -Werror. One build dir serves both the fuzz targets (fuzz/) and the sanitized unit tests.
#   scripts/sanitize_build.sh fuzz    the libraries and the fuzz targets
#   scripts/sanitize_build.sh tests   the libraries and the tests of HILS_SAN_TEST_DIRS
#   scripts/sanitize_build.sh         both
# The tests built are the C++ unit tests of the parts (HILS_SAN_TEST_DIRS, default
# "modbus config gateway plc_emulator"): every parser but sim's, the register image, the Modbus
# server, the ST compiler and engine. sim's tests are left out of the default (each runs 25-80 s
# under ASan, which would double CI; their numerics take no outside input, and sim's two parsers,
# scenario and WAMIT, are fuzz targets); HILS_SAN_TEST_DIRS="... sim" adds them. Left out: integration/, runner/ and apps/
# (closed-loop runs of minutes of plant time, 3-10x slower under ASan, which would double CI;
# the code they run is the units' code), web/ (node and chromium, no C++ of ours), scripts/,
# and the style check (run by the normal build).
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
B=build-san
JOBS=${HILS_JOBS:-$(nproc)}
((JOBS > 2)) && JOBS=2  # a shared 2-core machine: never more than two compilers
dirs=${HILS_SAN_TEST_DIRS:-modbus config gateway plc_emulator}
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$B" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DHILS_FUZZ=ON -DHILS_WERROR=ON -DHILS_BUILD_WEB=OFF -DHILS_WEB_TESTS=OFF \
  -DHILS_BUILD_BENCH=OFF "-DHILS_TEST_DIRS=${dirs// /;}" "${launcher[@]}" >/dev/null
echo "$dirs" >"$B/san_test_dirs.txt"  # scripts/test.sh names them in its summary
case $what in
  fuzz) cmake --build "$B" -j"$JOBS" --target hils_fuzz ;;
  tests) cmake --build "$B" -j"$JOBS" ;;
  all) cmake --build "$B" -j"$JOBS" && cmake --build "$B" -j"$JOBS" --target hils_fuzz ;;
  *) echo "sanitize_build.sh: fuzz, tests or nothing, not $what" >&2; exit 2 ;;
esac
