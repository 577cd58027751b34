#include "plc_emulator/runtime/runtime_stats.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hils::plc {

namespace {
constexpr int64_t kSub = int64_t{1} << SampleSeries::kSubBits;
constexpr int64_t kMaxNs = int64_t{100} * 1'000'000'000;  // 100 s: longer ones share the last

size_t BucketOf(double s) {
  const double ns_d = std::clamp(s * 1e9, 0.0, static_cast<double>(kMaxNs));
  const auto ns = static_cast<int64_t>(std::llround(ns_d));
  if (ns < kSub) return static_cast<size_t>(ns);
  const int e = 63 - __builtin_clzll(static_cast<unsigned long long>(ns));  // >= kSubBits
  const int shift = e - SampleSeries::kSubBits;
  return static_cast<size_t>(kSub + static_cast<int64_t>(shift) * kSub + ((ns >> shift) - kSub));
}

// The middle of a bucket, seconds.
double BucketMid(size_t i) {
  const auto idx = static_cast<int64_t>(i);
  if (idx < kSub) return static_cast<double>(idx) * 1e-9;
  const int64_t shift = (idx - kSub) / kSub;
  const int64_t lo = (kSub + (idx - kSub) % kSub) << shift;
  const double width = static_cast<double>(int64_t{1} << shift);
  return (static_cast<double>(lo) + (width - 1) / 2) * 1e-9;
}
}  // namespace

void SampleSeries::Add(double s) {
  if (count_ == 0) {
    min_ = max_ = s;
  } else {
    min_ = std::min(min_, s);
    max_ = std::max(max_, s);
  }
  sum_ += s;
  ++count_;
  const size_t b = BucketOf(s);
  if (b >= buckets_.size()) buckets_.resize(b + 1, 0);
  ++buckets_[b];
}

void SampleSeries::Clear() {
  buckets_.clear();
  count_ = 0;
  min_ = max_ = sum_ = 0;
}

Summary SampleSeries::Summarize() const {
  Summary r;
  r.count = count_;
  if (count_ == 0) return r;
  r.min_s = min_;
  r.max_s = max_;
  r.mean_s = sum_ / static_cast<double>(count_);
  auto pct = [&](double q) {
    // Nearest rank: the sample of rank ceil(q n), 1-based.
    const auto rank =
        std::max<int64_t>(1, static_cast<int64_t>(std::ceil(q * static_cast<double>(count_))));
    int64_t seen = 0;
    for (size_t i = 0; i < buckets_.size(); ++i) {
      seen += buckets_[i];
      if (seen >= rank) return std::clamp(BucketMid(i), min_, max_);
    }
    return max_;
  };
  r.p50_s = pct(0.50);
  r.p99_s = pct(0.99);
  return r;
}

namespace {
std::string Row(const char* name, const Summary& s) {
  if (s.count == 0) return fmt::format("  {:<14} (none)\n", name);
  return fmt::format("  {:<14} n={:<8} min {:9.1f}  p50 {:9.1f}  p99 {:9.1f}  max {:9.1f} us\n",
                     name, s.count, s.min_s * 1e6, s.p50_s * 1e6, s.p99_s * 1e6, s.max_s * 1e6);
}
std::string Json(const Summary& s) {
  return fmt::format(
      R"({{"count": {}, "min_us": {:.3f}, "p50_us": {:.3f}, "p99_us": {:.3f}, "max_us": {:.3f}, "mean_us": {:.3f}}})",
      s.count, s.min_s * 1e6, s.p50_s * 1e6, s.p99_s * 1e6, s.max_s * 1e6, s.mean_s * 1e6);
}
}  // namespace

std::string RuntimeReport::Format() const {
  std::string out =
      link
          ? fmt::format(
                "softplc: {} cycle {:.1f} ms: {} cycles, {} scans, {} overruns, {} link-down "
                "cycles, {} reconnects, {} Modbus exceptions, {} requests, PLC {}\n",
                lockstep ? "lockstep" : "realtime", cycle_s * 1e3, cycles, scans, overruns,
                link_down_cycles, reconnects, modbus_exceptions, requests, stopped ? "STOP" : "RUN")
          : fmt::format(
                "softplc: {} cycle {:.1f} ms: {} cycles, {} scans, {} overruns, no runtime link "
                "(the program's MB_CLIENT jobs do the I/O), PLC {}\n",
                lockstep ? "lockstep" : "realtime", cycle_s * 1e3, cycles, scans, overruns,
                stopped ? "STOP" : "RUN");
  if (stopped && !fault.empty()) out += "  fault: " + fault + "\n";
  if (link_lost) out += fmt::format("  link lost: down for {:.1f} s at the end\n", link_down_s);
  if (stale_sample_warnings > 0) {
    out += fmt::format("  sample_id stalled {} times with the link up\n", stale_sample_warnings);
  }
  out += Row("cycle time", cycle_time);
  out += Row("execute", execute);
  if (!lockstep) {
    out += Row("wake latency", wake_latency);
    out += Row("period", period);
  }
  if (link) {
    out += Row("rtt read", rtt_read);
    out += Row("rtt write", rtt_write);
    if (lockstep) out += Row(fused ? "rtt FC23" : "rtt step", rtt_step);
  }
  return out;
}

std::string RuntimeReport::ToJson() const {
  return fmt::format(
      R"({{"lockstep": {}, "fused": {}, "cycle_ms": {}, "cycles": {}, "scans": {}, "overruns": {}, )"
      R"("link_down_cycles": {}, "reconnects": {}, "modbus_exceptions": {}, "requests": {}, )"
      R"("link_lost": {}, "link_down_s": {:.3f}, "stale_sample_warnings": {}, )"
      R"("stopped": {}, "cycle_time": {}, "execute": {}, "wake_latency": {}, "period": {}, )"
      R"("rtt_read": {}, "rtt_write": {}, "rtt_step": {}}})",
      lockstep, fused, cycle_s * 1e3, cycles, scans, overruns, link_down_cycles, reconnects,
      modbus_exceptions, requests, link_lost, link_down_s, stale_sample_warnings, stopped,
      Json(cycle_time), Json(execute), Json(wake_latency), Json(period), Json(rtt_read),
      Json(rtt_write), Json(rtt_step));
}

}  // namespace hils::plc
