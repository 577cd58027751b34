#!/bin/sh
# A test whose dependency is missing: skip (exit 77) on a developer's machine; in CI (CI=true)
# a missing tool is a failure. Only ../shared data may be absent in CI, and those tests skip
# on their own. Usage: missing_dependency.sh "what is missing"
echo "missing dependency: $1"
if [ "${CI:-}" = true ]; then
  echo "FAIL: CI=true, and in CI a missing tool fails (scripts/setup.sh installs it)"
  exit 1
fi
exit 77
