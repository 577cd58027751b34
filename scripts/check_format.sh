#!/usr/bin/env bash
# Style check (a CTest test, so CI runs it): clang-format in check mode over every C++ source the
# repository tracks, against .clang-format. Lists the files that would change; exit 1 if any.
set -uo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || exec scripts/missing_dependency.sh "clang-format (apt-get install clang-format)"
mapfile -t files < <(git ls-files '*.cc' '*.h')
((${#files[@]})) || { echo "check_format: no C++ sources found (not a git checkout?)"; exit 1; }
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  echo "check_format: ${#bad[@]} of ${#files[@]} files are not clang-formatted (clang-format -i FILE):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} files clang-formatted"
