#!/usr/bin/env bash
# Sets up (if needed) and runs the whole test suite. Above the last line: each skipped test by
# name, with the reason it printed. The last line is the count of passed, failed and skipped
# tests (from ctest's own summary), so a reader of the log sees it last. With CI=true a test
# whose tool is missing fails instead of skipping (only ../shared data may be absent).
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
if [[ -n "$total" && -n "$failed" ]]; then
  echo "ctest: $((total - failed - skipped)) passed, $failed failed, $skipped skipped"
fi
exit "$rc"
