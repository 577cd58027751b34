// Results folder writer: timeseries.csv (flushed row by row) and summary.json.
//
// timeseries.csv: optional `# key: value` metadata lines, one header row with units in the column
// names (docs/architecture.md), then one row per logged step. Values are SI inside and converted to
// the column's edge unit (deg, kN, %) here, once. The last column, plant_status, is the status
// word as an integer (bits: sim/signals.h PlantStatusBit). Rows are written with a fixed format, so
// a deterministic run gives a byte-identical file.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "sim/results/kpi.h"
#include "sim/signals.h"

namespace hils::sim {

/// One logged row: a signal frame plus the reference depth the KPIs use.
struct LogRow {
  SignalFrame signals{};
  double wave_elevation_m = 0.0;
  double target_depth_m = 0.0;  // reference set-point trajectory (ramped when lowering)
  uint32_t fault_mask = 0;      // `fault` column: bit i = the scenario's faults[i] is active
};

/// The fixed CSV columns, in order.
const std::vector<std::string>& TimeseriesColumns();

/// Writes DIR/timeseries.csv as rows arrive, through a 1 MiB buffer that is handed to the OS at
/// the first row written kFlushInterval or more after the last hand-over, and at Close() (which
/// the destructor and the commands' SIGINT/SIGTERM handling reach): a killed process loses at
/// most the rows of the last 100 ms of wall time, and the file ends in a complete row.
class TimeseriesWriter {
 public:
  /// Creates DIR (and parents) and the file; throws std::runtime_error on I/O failure.
  /// fault_column: a last column `fault` (LogRow::fault_mask), for a scenario with faults.
  TimeseriesWriter(const std::string& dir,
                   const std::vector<std::pair<std::string, std::string>>& metadata,
                   bool fault_column = false);
  ~TimeseriesWriter();
  TimeseriesWriter(const TimeseriesWriter&) = delete;
  TimeseriesWriter& operator=(const TimeseriesWriter&) = delete;

  static constexpr std::chrono::milliseconds kFlushInterval{100};

  void Write(const LogRow& row);
  void Close();
  long rows() const { return rows_; }

 private:
  std::FILE* file_ = nullptr;
  std::chrono::steady_clock::time_point last_flush_;
  long rows_ = 0;
  bool fault_column_ = false;
};

/// Writes `text` to `path` atomically: a temporary beside it (named for this process, so two
/// writers never share one), then rename. Throws std::runtime_error on I/O failure.
void WriteFileAtomic(const std::string& path, const std::string& text);

/// The whole of a file; throws std::runtime_error("path: cannot open").
std::string ReadTextFile(const std::string& path);

/// Writes DIR/summary.json (atomically: temp file then rename).
void WriteSummaryJson(const std::string& dir, const RunSummary& summary);

/// Reads a timeseries.csv back (tests, report): column names and rows of numbers.
struct Timeseries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const;  // -1 if absent
};
Timeseries ReadTimeseriesCsv(const std::string& path);

/// Only the named columns of a timeseries.csv, in the order asked; a name the file lacks gives
/// an empty vector (the caller decides whether that is an error). Throws on a short row or a
/// cell that is not a number, with path:line.
std::vector<std::vector<double>> ReadTimeseriesColumns(const std::string& path,
                                                       const std::vector<std::string>& names);

}  // namespace hils::sim
