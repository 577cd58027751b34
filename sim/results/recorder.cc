#include "sim/results/recorder.h"

#include <unistd.h>

#include "config/loader/json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hils::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The plant_status column: the status bits (sim/signals.h PlantStatusBit) as one integer; a
// value no uint32 holds (NaN, negative) is written as 0, never as a fraction.
uint32_t StatusWord(double v) {
  return v >= 0.0 && v <= 4294967295.0 ? static_cast<uint32_t>(v) : 0u;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "null"; }

}  // namespace

const std::vector<std::string>& TimeseriesColumns() {
  static const std::vector<std::string> kColumns = {"t_s",
                                                    "wave_elevation_m",
                                                    "vessel_heave_m",
                                                    "vessel_roll_deg",
                                                    "vessel_pitch_deg",
                                                    "tip_heave_m",
                                                    "tip_heave_velocity_mps",
                                                    "manifold_depth_m",
                                                    "manifold_velocity_mps",
                                                    "target_depth_m",
                                                    "rope_payout_m",
                                                    "rope_tension_kN",
                                                    "winch_speed_mps",
                                                    "valve_cmd_pct",
                                                    "plant_status"};
  return kColumns;
}

TimeseriesWriter::TimeseriesWriter(const std::string& dir,
                                   const std::vector<std::pair<std::string, std::string>>& metadata,
                                   bool fault_column)
    : fault_column_(fault_column) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/timeseries.csv";
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  for (const auto& [k, v] : metadata) std::fprintf(file_, "# %s: %s\n", k.c_str(), v.c_str());
  const auto& cols = TimeseriesColumns();
  for (size_t i = 0; i < cols.size(); ++i) {
    std::fprintf(file_, "%s%s", i ? "," : "", cols[i].c_str());
  }
  if (fault_column_) std::fputs(",fault", file_);
  std::fputc('\n', file_);
  std::fflush(file_);
  last_flush_ = std::chrono::steady_clock::now();
}

TimeseriesWriter::~TimeseriesWriter() { Close(); }

void TimeseriesWriter::Close() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

void TimeseriesWriter::Write(const LogRow& row) {
  if (!file_) return;
  const SignalFrame& s = row.signals;
  std::string line = fmt::format(
      "{:.4f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.4f},{:.5f},"
      "{:.4f},{}\n",
      At(s, Signal::kSimTime), row.wave_elevation_m, At(s, Signal::kVesselHeave),
      At(s, Signal::kVesselRoll) * kRadToDeg, At(s, Signal::kVesselPitch) * kRadToDeg,
      At(s, Signal::kTipHeave), At(s, Signal::kTipHeaveVelocity), At(s, Signal::kManifoldDepth),
      At(s, Signal::kManifoldVelocity), row.target_depth_m, At(s, Signal::kRopePayout),
      At(s, Signal::kRopeTension) / 1000.0, At(s, Signal::kWinchSpeed),
      At(s, Signal::kValveCmd) * 100.0, StatusWord(At(s, Signal::kPlantStatus)));
  if (fault_column_) line.insert(line.size() - 1, fmt::format(",{}", row.fault_mask));
  std::fputs(line.c_str(), file_);
  ++rows_;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_flush_ >= kFlushInterval) {
    std::fflush(file_);
    last_flush_ = now;
  }
}

void WriteSummaryJson(const std::string& dir, const RunSummary& summary) {
  std::filesystem::create_directories(dir);
  std::ostringstream o;
  o << "{\n  \"metadata\": {";
  bool first = true;
  for (const auto& [k, v] : summary.metadata) {
    o << (first ? "\n" : ",\n") << "    " << config::JsonQuote(k) << ": " << config::JsonQuote(v);
    first = false;
  }
  o << "\n  },\n";
  o << "  \"evaluation_start_s\": " << JsonNumber(summary.evaluation_start_s) << ",\n";
  o << "  \"duration_s\": " << JsonNumber(summary.duration_s) << ",\n";
  o << "  \"lowering\": " << (summary.lowering ? "true" : "false") << ",\n";
  o << "  \"depth_error_peak_m\": " << JsonNumber(summary.depth_error_m.peak()) << ",\n";
  o << "  \"depth_error_rms_m\": " << JsonNumber(summary.depth_error_m.rms()) << ",\n";
  o << "  \"velocity_error_peak_mps\": " << JsonNumber(summary.velocity_error_mps.peak()) << ",\n";
  o << "  \"velocity_error_rms_mps\": " << JsonNumber(summary.velocity_error_mps.rms()) << ",\n";
  o << "  \"evaluated_samples\": " << summary.depth_error_m.count() << ",\n";
  // The same KPIs over the whole record (every plant step, the start transient included).
  o << "  \"depth_error_peak_whole_m\": " << JsonNumber(summary.depth_error_whole_m.peak())
    << ",\n";
  o << "  \"depth_error_rms_whole_m\": " << JsonNumber(summary.depth_error_whole_m.rms()) << ",\n";
  o << "  \"velocity_error_peak_whole_mps\": "
    << JsonNumber(summary.velocity_error_whole_mps.peak()) << ",\n";
  o << "  \"velocity_error_rms_whole_mps\": " << JsonNumber(summary.velocity_error_whole_mps.rms())
    << ",\n";
  o << "  \"whole_record_samples\": " << summary.depth_error_whole_m.count() << ",\n";
  // Rope over the evaluation window; the first numeric fault's time, when there was one.
  o << "  \"rope_tension_peak_kN\": " << JsonNumber(summary.rope.tension_peak_kN()) << ",\n";
  o << "  \"rope_slack_events\": " << summary.rope.slack_events();
  if (std::isfinite(summary.numeric_fault_t_s))
    o << ",\n  \"numeric_fault_t_s\": " << JsonNumber(summary.numeric_fault_t_s);
  for (const auto& [k, v] : summary.extra) {
    o << ",\n  " << config::JsonQuote(k) << ": " << JsonNumber(v);
  }
  if (!summary.faults.empty()) {
    o << ",\n  \"faults\": [";
    for (size_t i = 0; i < summary.faults.size(); ++i) {
      const FaultReport& f = summary.faults[i];
      const double latency = f.reaction_t_s - f.at_s;
      o << (i ? ",\n" : "\n") << "    {\"index\": " << i
        << ", \"kind\": " << config::JsonQuote(f.kind)
        << ", \"signal\": " << (f.signal.empty() ? "null" : config::JsonQuote(f.signal))
        << ", \"at_s\": " << JsonNumber(f.at_s) << ", \"duration_s\": " << JsonNumber(f.duration_s)
        << ", \"value\": " << JsonNumber(f.value)
        << ", \"description\": " << config::JsonQuote(f.description)
        << ", \"reaction\": " << (f.reaction.empty() ? "null" : config::JsonQuote(f.reaction))
        << ", \"reaction_t_s\": " << JsonNumber(f.reaction_t_s)
        << ", \"reaction_after_s\": " << JsonNumber(latency) << "}";
    }
    o << "\n  ]";
  }
  o << "\n}\n";
  WriteFileAtomic(dir + "/summary.json", o.str());
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = fmt::format("{}.{}.tmp", path, getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error(fmt::format("{}: cannot open for writing", tmp));
    f << text;
    f.flush();
    if (!f) throw std::runtime_error(fmt::format("{}: write failed", tmp));
  }
  std::filesystem::rename(tmp, path);
}

int Timeseries::Column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Timeseries ReadTimeseriesCsv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  Timeseries ts;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (ts.columns.empty()) {
      ts.columns = cells;
      continue;
    }
    std::vector<double> row;
    for (const auto& c : cells) row.push_back(std::stod(c));
    ts.rows.push_back(std::move(row));
  }
  return ts;
}

}  // namespace hils::sim
