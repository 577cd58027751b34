// A GoogleTest case whose tool is missing (pymodbus, mbpoll, libmodbus's examples): skipped on a
// developer's machine, failed in CI (CI=true), where scripts/setup.sh must have installed it.
// Missing ../shared data is not a missing tool: those tests GTEST_SKIP as before.
#pragma once

#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

namespace hils::testing {
inline bool InCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}
}  // namespace hils::testing

// Returns from the test: FAIL() under CI=true, GTEST_SKIP() otherwise; `what` names the tool.
#define HILS_MISSING_DEPENDENCY(what)                                                       \
  do {                                                                                      \
    if (::hils::testing::InCi()) FAIL() << "missing dependency (CI=true: fails): " << what; \
    GTEST_SKIP() << "missing dependency: " << what;                                         \
  } while (0)
