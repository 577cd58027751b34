// Timing statistics of the scan runtime: cycle time, wake-up latency, period jitter, Modbus RTT.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hils::plc {

/// min/p50/p99/max of a series of durations, seconds.
struct Summary {
  int64_t count = 0;
  double min_s = 0, p50_s = 0, p99_s = 0, max_s = 0, mean_s = 0;
};

/// A histogram of durations for percentiles in bounded memory: whole nanoseconds below 1024 ns,
/// above that 1024 buckets per octave (a bucket is at most 0.1 % of its value wide); p50/p99 are
/// the middle of the nearest-rank sample's bucket, within min..max. min/max/mean are exact.
/// (A list of every sample, as before, grew 8 bytes per sample per series: some 20 MB an hour
/// for a 10 ms soft-PLC, bench/soak.sh.) At most ~28 k buckets (100 s), allocated as reached.
class SampleSeries {
 public:
  static constexpr int kSubBits = 10;  // 1024 buckets per octave
  void Add(double seconds);
  Summary Summarize() const;
  void Clear();
  int64_t count() const { return count_; }
  size_t buckets() const { return buckets_.size(); }  // the memory it holds, 8 bytes each

 private:
  std::vector<int64_t> buckets_;
  int64_t count_ = 0;
  double min_ = 0, max_ = 0, sum_ = 0;
};

/// Counters and series of one runtime; Format() renders the report printed at exit / SIGUSR1.
struct RuntimeReport {
  int64_t cycles = 0;
  int64_t scans = 0;     // cycles in which the program executed (RUN, link up)
  int64_t overruns = 0;  // cycles whose work ended after the next deadline
  int64_t link_down_cycles = 0;
  int64_t reconnects = 0;
  int64_t modbus_exceptions = 0;
  int64_t requests = 0;
  int64_t connects = 0;  // successful connects (the first one and every reconnect)
  // The link was established at least once and was down when the runtime ended (lost and not
  // back: `hils softplc` exits 4); link_down_s is how long it had been down then (wall).
  bool link_lost = false;
  double link_down_s = 0.0;
  int64_t stale_sample_warnings = 0;  // sample_id-unchanged warnings (ScanRuntime)
  bool stopped = false;               // PLC in STOP
  bool link = true;   // false: no runtime link (an S7 program's MB_CLIENT jobs do the I/O)
  std::string fault;  // diagnostic of the STOP
  bool lockstep = false;
  bool fused = false;  // lockstep with one FC23 per cycle: rtt_step is that FC23
  double cycle_s = 0.01;
  Summary cycle_time;                     // work per cycle (read + execute + write [+ step])
  Summary wake_latency;                   // actual wake - absolute deadline (realtime only)
  Summary period;                         // interval between successive wakes (realtime only)
  Summary execute;                        // ST scan alone
  Summary rtt_read, rtt_write, rtt_step;  // Modbus round trips (fused: rtt_step = FC23)

  std::string Format() const;
  std::string ToJson() const;
};

}  // namespace hils::plc
