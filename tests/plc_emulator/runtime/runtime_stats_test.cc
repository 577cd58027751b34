// SampleSeries: percentiles from its bounded histogram against the exact nearest-rank ones.
#include "plc_emulator/runtime/runtime_stats.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace hils::plc {
namespace {

double NearestRank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

TEST(SampleSeriesTest, EmptyIsZero) {
  SampleSeries s;
  const Summary r = s.Summarize();
  EXPECT_EQ(r.count, 0);
  EXPECT_EQ(r.p99_s, 0.0);
}

TEST(SampleSeriesTest, PercentilesWithinATenthOfAPercent) {
  std::mt19937 rng(14);
  std::lognormal_distribution<double> d(std::log(2e-3), 1.5);  // ~2 ms, tails to seconds
  SampleSeries s;
  std::vector<double> all;
  for (int i = 0; i < 200000; ++i) {
    const double x = d(rng);
    s.Add(x);
    all.push_back(x);
  }
  const Summary r = s.Summarize();
  EXPECT_EQ(r.count, 200000);
  EXPECT_EQ(r.min_s, *std::min_element(all.begin(), all.end()));
  EXPECT_EQ(r.max_s, *std::max_element(all.begin(), all.end()));
  for (const auto& [q, got] : {std::pair{0.50, r.p50_s}, std::pair{0.99, r.p99_s}}) {
    const double want = NearestRank(all, q);
    EXPECT_NEAR(got, want, want * 1e-3) << "q " << q;
  }
}

TEST(SampleSeriesTest, SmallValuesExactToTheNanosecond) {
  SampleSeries s;
  for (int ns : {3, 500, 700, 1000, 1023}) s.Add(ns * 1e-9);
  const Summary r = s.Summarize();
  EXPECT_NEAR(r.p50_s, 700e-9, 1e-15);
  EXPECT_NEAR(r.p99_s, 1023e-9, 1e-15);
}

TEST(SampleSeriesTest, OutOfRangeValuesStayWithinMinMax) {
  SampleSeries s;
  s.Add(-1e-6);  // a clock step: counted, in the first bucket
  s.Add(500.0);  // beyond the 100 s range: the last bucket
  const Summary r = s.Summarize();
  EXPECT_EQ(r.min_s, -1e-6);
  EXPECT_EQ(r.max_s, 500.0);
  EXPECT_GE(r.p50_s, -1e-6);
  EXPECT_LE(r.p99_s, 500.0);
  s.Clear();
  EXPECT_EQ(s.Summarize().count, 0);
}

TEST(SampleSeriesTest, MemoryDoesNotGrowWithSamples) {
  SampleSeries s;
  for (int i = 0; i < 1000000; ++i) s.Add(0.010 + 1e-6 * (i % 5000));  // 10..15 ms
  // The largest, 14.999 ms, is bucket 13 * 1024 + (14999000 >> 13) = 15142: 15143 buckets,
  // 118 kB, where the million samples took 8 MB.
  EXPECT_EQ(s.buckets(), 15143u);
  EXPECT_EQ(s.Summarize().count, 1000000);
  EXPECT_NEAR(s.Summarize().p50_s, 0.0125, 0.0125 * 1e-3);
}

}  // namespace
}  // namespace hils::plc
