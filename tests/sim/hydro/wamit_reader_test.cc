// The WAMIT importer's parsing on small synthetic files (ParseWamit, no reference data needed):
// a minimal set imports, and malformed records are refused with "file:line: message" instead of
// indexing a 6x6 matrix out of range (fuzz/corpus/wamit/crash_* are the fuzzer's inputs).
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/hydro/wamit_reader.h"

namespace hils::sim::hydro {
namespace {

WamitFiles Minimal() {
  WamitFiles f;
  f.gdf = {"f.gdf", "header\n1.0 9.81   ULEN GRAV\n0 1   ISX ISY\n"};
  f.out = {"f.out",
           " Volumes (VOLX,VOLY,VOLZ):  100.0 100.0 100.0\n"
           " Center of Buoyancy (Xb,Yb,Zb):  0.0 0.0 -1.0\n"};
  f.frc = {"f.frc", "header\n1 0 1 1 0 0 0 0 1\n-1.0\n5 0 0\n0 10 0\n0 0 10\n"};
  f.hst = {"f.hst", "3 3 1.0\n"};
  f.f1 = {"f.1", "10.0 3 3 0.5 0.1\n"};
  f.f3 = {"f.3", "10.0 0.0 3 1.0 0.0 1.0 0.0\n"};
  return f;
}

std::string Error(const WamitFiles& f) {
  try {
    ParseWamit(f);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(imported)";
}

TEST(WamitReader, MinimalSetImports) {
  const HydroDatabase db = ParseWamit(Minimal());
  ASSERT_EQ(db.omega_rad_s.size(), 1u);
  ASSERT_EQ(db.heading_rad.size(), 1u);
  EXPECT_GT(db.added_mass[0](2, 2), 0.0);
}

TEST(WamitReader, NonFiniteOrFractionalModeIndexIsRefusedWithItsLine) {
  for (const char* hst : {"nan 3 1.0\n", "3 inf 1.0\n", "2.5 3 1.0\n", "3 3 1.0\n0x1p1 7 1\n"}) {
    WamitFiles f = Minimal();
    f.hst.text = hst;
    EXPECT_THAT(Error(f), testing::HasSubstr("f.hst:")) << hst;
  }
  for (const char* one : {"10.0 nan 3 0.5 0.1\n", "10.0 3 1.5 0.5 0.1\n", "nan 3 3 0.5 0.1\n"}) {
    WamitFiles f = Minimal();
    f.f1.text = one;
    EXPECT_THAT(Error(f), testing::HasSubstr("f.1:1:")) << one;
  }
  for (const char* three :
       {"10.0 0.0 nan 1 0 1 0\n", "nan 0.0 3 1 0 1 0\n", "10.0 nan 3 1 0 1 0\n"}) {
    WamitFiles f = Minimal();
    f.f3.text = three;
    EXPECT_THAT(Error(f), testing::HasSubstr("f.3:1:")) << three;
  }
}

TEST(WamitReader, RaoModeIndexIsChecked) {
  EXPECT_THROW(ParseWamitRao({"f.4", "10.0 90.0 nan 1 0 1 0\n"}), std::runtime_error);
  EXPECT_EQ(ParseWamitRao({"f.4", "10.0 90.0 3 1 0 1 0\n"}).values.size(), 1u);
}

}  // namespace
}  // namespace hils::sim::hydro
