#include "sim/results/recorder.h"

#include <unistd.h>

#include "config/loader/json.h"

#include <charconv>
#include <cmath>
#include <cstring>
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
  // Fixed-point cells by std::to_chars (correctly rounded, as printf's %.Nf; no format string
  // parsed and no string built per row).
  // A fixed-point double has at most 309 + 1 + 1 + 5 characters: 17 cells always fit.
  char line[17 * 320];
  char* p = line;
  char* const end = line + sizeof(line) - 8;
  auto cell = [&](double v, int decimals) {
    if (p != line) *p++ = ',';
    p = std::to_chars(p, end, v, std::chars_format::fixed, decimals).ptr;
  };
  cell(At(s, Signal::kSimTime), 4);
  cell(row.wave_elevation_m, 5);
  cell(At(s, Signal::kVesselHeave), 5);
  cell(At(s, Signal::kVesselRoll) * kRadToDeg, 5);
  cell(At(s, Signal::kVesselPitch) * kRadToDeg, 5);
  cell(At(s, Signal::kTipHeave), 5);
  cell(At(s, Signal::kTipHeaveVelocity), 5);
  cell(At(s, Signal::kManifoldDepth), 5);
  cell(At(s, Signal::kManifoldVelocity), 5);
  cell(row.target_depth_m, 5);
  cell(At(s, Signal::kRopePayout), 5);
  cell(At(s, Signal::kRopeTension) / 1000.0, 4);
  cell(At(s, Signal::kWinchSpeed), 5);
  cell(At(s, Signal::kValveCmd) * 100.0, 4);
  *p++ = ',';
  p = std::to_chars(p, end, StatusWord(At(s, Signal::kPlantStatus))).ptr;
  if (fault_column_) {
    *p++ = ',';
    p = std::to_chars(p, end, row.fault_mask).ptr;
  }
  *p++ = '\n';
  std::fwrite(line, 1, p - line, file_);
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

namespace {

// Calls on_line(line_no, begin, end) for each line of a file that is neither empty nor a `#`
// comment; the whole file is read at once and split with memchr.
template <typename OnLine>
void ForEachCsvLine(const std::string& path, OnLine on_line) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", path));
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const char* p = text.data();
  const char* const end = p + text.size();
  long line_no = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!eol) eol = end;
    ++line_no;
    const char* line_end = eol > p && eol[-1] == '\r' ? eol - 1 : eol;
    if (line_end > p && *p != '#') on_line(line_no, p, line_end);
    p = eol + 1;
  }
}

std::vector<std::string> SplitHeader(const char* p, const char* end) {
  std::vector<std::string> out;
  for (const char* c = p; c <= end;) {
    const char* comma = static_cast<const char*>(std::memchr(c, ',', end - c));
    if (!comma) comma = end;
    out.emplace_back(c, comma);
    c = comma + 1;
  }
  return out;
}

// One cell at c (up to a comma or end), parsed exactly (from_chars, as stod); returns the
// character after its comma.
const char* ParseCell(const char* c, const char* end, double* v, const std::string& path,
                      long line_no, size_t column) {
  const auto [next, ec] = std::from_chars(c, end, *v);
  if (ec != std::errc() || (next != end && *next != ',')) {
    throw std::runtime_error(
        fmt::format("{}:{}: column {}: not a number", path, line_no, column + 1));
  }
  return next + 1;
}

}  // namespace

Timeseries ReadTimeseriesCsv(const std::string& path) {
  Timeseries ts;
  ForEachCsvLine(path, [&](long line_no, const char* p, const char* end) {
    if (ts.columns.empty()) {
      ts.columns = SplitHeader(p, end);
      return;
    }
    std::vector<double>& row = ts.rows.emplace_back();
    row.reserve(ts.columns.size());
    for (const char* c = p; c <= end;) {
      double v = 0.0;
      c = ParseCell(c, end, &v, path, line_no, row.size());
      row.push_back(v);
    }
  });
  return ts;
}

std::vector<std::vector<double>> ReadTimeseriesColumns(const std::string& path,
                                                       const std::vector<std::string>& names) {
  std::vector<std::vector<double>> out(names.size());
  std::vector<int> want;  // per file column: index into names, or -1
  size_t last_wanted = 0;
  bool header = true;
  ForEachCsvLine(path, [&](long line_no, const char* p, const char* end) {
    if (header) {
      header = false;
      const std::vector<std::string> columns = SplitHeader(p, end);
      want.assign(columns.size(), -1);
      for (size_t i = 0; i < names.size(); ++i) {
        for (size_t c = 0; c < columns.size(); ++c) {
          if (columns[c] == names[i]) {
            want[c] = static_cast<int>(i);
            last_wanted = std::max(last_wanted, c + 1);
          }
        }
      }
      return;
    }
    const char* c = p;
    for (size_t col = 0; col < last_wanted; ++col) {
      if (c > end) throw std::runtime_error(fmt::format("{}:{}: short row", path, line_no));
      if (want[col] < 0) {
        const char* comma = static_cast<const char*>(std::memchr(c, ',', end - c));
        c = comma ? comma + 1 : end + 1;
        continue;
      }
      double v = 0.0;
      c = ParseCell(c, end, &v, path, line_no, col);
      out[want[col]].push_back(v);
    }
  });
  return out;
}

}  // namespace hils::sim
