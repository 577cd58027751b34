#!/usr/bin/env bash
# Sets up (if needed) and runs the whole test suite. Above the last line: each skipped test by
# name, with the reason it printed. The last line is the count of passed, failed and skipped
# tests (from ctest's own summary), so a reader of the log sees it last. With CI=true a test
# whose tool is missing fails instead of skipping (only ../shared data may be absent).
#
# Then the sanitizer stage (docs/reliability.md, "Fuzzing"; HILS_SANITIZE=0 skips it, CI never
# does): build-san/ (clang, ASan + UBSan, scripts/sanitize_build.sh), the C++ unit tests of the
# parts there (halt on the first finding), and each fuzz target for 60 s on its corpus
# (scripts/fuzz.sh, two at a time). The last line counts all three: each sanitized test and each
# fuzz target is one test (a fuzz target passes with no finding); the line above it splits them.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit $?
cd build
log=$(mktemp)
ctest --output-on-failure -j"$(nproc)" --timeout 900 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
total=$(sed -n 's/.*tests failed out of \([0-9]*\).*/\1/p' "$log" | tail -1)
failed=$(sed -n 's/.*, \([0-9]*\) tests failed out of.*/\1/p' "$log" | tail -1)
skipped=$(grep -c '(Skipped)' "$log" || true)
# The reason of each skip, from the full output CTest keeps in LastTest.log: GoogleTest's line
# after "Skipped", or a script's "SKIP: ..." / "missing dependency: ..." line.
if ((skipped)); then
  echo
  echo "skipped tests:"
  sed -n 's/^[[:space:]]*[0-9]* - \(.*\) (Skipped)$/\1/p' "$log" | while read -r name; do
    why=$(awk -v t="$name" '
        /^[0-9]+\/[0-9]+ Test: / { l = $0; sub(/^[0-9]+\/[0-9]+ Test: /, "", l); on = (l == t); next }
        on && /^"/ && /end time/ { exit }
        on && after { sub(/^ +/, ""); print; exit }
        on && /: Skipped$/ { after = 1; next }
        on && /^(SKIP: |missing dependency: )/ { print; exit }' Testing/Temporary/LastTest.log)
    echo "  skipped: $name: ${why:-(no reason printed)}"
  done
fi
rm -f "$log"
cd ..

# The sanitizer stage: the same counts for build-san's tests, and one per fuzz target.
san_line="sanitizers: skipped (HILS_SANITIZE=0)"
fuzz_line="fuzz: skipped (HILS_SANITIZE=0)"
san_total=0 san_failed=0 san_skipped=0 fuzz_total=0 fuzz_failed=0
if [[ ${HILS_SANITIZE:-1} != 0 ]]; then
  t0=$SECONDS
  if ! bash scripts/sanitize_build.sh; then
    echo "test.sh: the sanitizer build failed" >&2
    san_total=1 san_failed=1
    rc=1
  else
    t1=$SECONDS
    export ASAN_OPTIONS=abort_on_error=1:halt_on_error=1:detect_leaks=1:symbolize=1
    export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
    [[ -f fuzz/lsan.supp ]] && export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp
    slog=$(mktemp)
    # Wall-clock tests are the normal build's: under ASan a plant step is 3-10x slower, so a
    # realtime clock falls behind by design (not a finding) and their timing bounds do not hold.
    (cd build-san && ctest --output-on-failure -j2 --timeout 900 \
      -E 'Realtime|LoopLatency|RequestedRate' 2>&1) | tee "$slog"
    src=${PIPESTATUS[0]}
    ((src)) && rc=1
    san_total=$(sed -n 's/.*tests failed out of \([0-9]*\).*/\1/p' "$slog" | tail -1)
    san_failed=$(sed -n 's/.*, \([0-9]*\) tests failed out of.*/\1/p' "$slog" | tail -1)
    san_skipped=$(grep -c '(Skipped)' "$slog" || true)
    : "${san_total:=0}" "${san_failed:=1}"
    rm -f "$slog"
    t2=$SECONDS
    flog=$(mktemp)
    bash scripts/fuzz.sh --no-build --seconds "${HILS_FUZZ_SECONDS:-60}" | tee "$flog"
    ((PIPESTATUS[0])) && rc=1
    fuzz_total=$(grep -c '^fuzz: .*findings' "$flog" || true)
    fuzz_failed=$(grep -c '^fuzz: .*findings [1-9]' "$flog" || true)
    rm -f "$flog"
    san_line="sanitizers (ASan+UBSan, build-san, tests/ $(cat build-san/san_test_dirs.txt)): $((san_total - san_failed - san_skipped)) passed, $san_failed failed, $san_skipped skipped; build $((t1 - t0)) s, tests $((t2 - t1)) s"
    fuzz_line="fuzz: $fuzz_total targets, $fuzz_failed with findings, $((SECONDS - t2)) s"
  fi
fi
echo
echo "normal: $((${total:-0} - ${failed:-0} - skipped)) passed, ${failed:-?} failed, $skipped skipped"
echo "$san_line"
echo "$fuzz_line"
if [[ -n "$total" && -n "$failed" ]]; then
  all=$((total + san_total + fuzz_total))
  all_failed=$((failed + san_failed + fuzz_failed))
  all_skipped=$((skipped + san_skipped))
  echo "ctest: $((all - all_failed - all_skipped)) passed, $all_failed failed, $all_skipped skipped"
fi
exit "$rc"
