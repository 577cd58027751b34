// HTML results report of a results folder (`hils report DIR`).
//
// Reads DIR/timeseries.csv and DIR/summary.json (and, if present, the uncontrolled baseline in
// DIR/uncontrolled/ or DIR/../none/) and writes DIR/report.html, self-contained (inline SVG and
// CSS, no scripts, opens offline), plus each figure as DIR/fig_*.svg. Series are decimated to at
// most kMaxPointsPerSeries points, keeping each bucket's min and max so peaks survive.
// A timeseries.csv with a `fault` column (scripted faults, docs/faults.md) gets a translucent band
// per fault and active interval over every time-series panel and a fault table; without one the
// output is unchanged.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim/results/kpi.h"

namespace hils::sim {

/// Upper bound of plotted points per series.
inline constexpr size_t kMaxPointsPerSeries = 2000;

/// The flat summary.json shape written by WriteSummaryJson.
struct SummaryJson {
  std::map<std::string, std::string> metadata;
  std::map<std::string, double> numbers;  // null is stored as NaN
  std::map<std::string, bool> flags;
  std::vector<FaultReport> faults;  // "faults": [...], in index order (empty if absent)
};

/// `s` with & < > " escaped for HTML text and attributes.
std::string HtmlEscape(const std::string& s);
/// The report pages' opening: doctype, <head> with `title` and the one style sheet, <body>.
std::string HtmlPageHead(const std::string& title);

/// Parses a flat summary.json; throws std::runtime_error("path: message") on I/O or syntax error.
SummaryJson ReadSummaryJson(const std::string& path);

/// Min/max-per-bucket decimation of (x, y) to at most max_points points, in x order.
std::vector<std::pair<double, double>> Decimate(const std::vector<double>& x,
                                                const std::vector<double>& y, size_t max_points);

/// The active intervals [start, end) of bit `bit` of a `fault` bit-mask column over times t: a
/// run of rows with the bit set spans from its first row's t to the next row's t (to the last
/// row's t if it runs to the end of the data), so a fault active for at_s <= t < at_s + duration_s
/// sampled at those rows gives [at_s, at_s + duration_s).
std::vector<std::pair<double, double>> FaultIntervals(const std::vector<double>& t,
                                                      const std::vector<double>& mask, int bit);

struct ReportFiles {
  std::string html_path;
  std::vector<std::string> figure_paths;
  std::string uncontrolled_dir;  // empty if no baseline was found
};

/// Writes DIR/report.html and DIR/fig_*.svg. Validates every input before writing anything;
/// throws std::runtime_error with a clear message on a missing or malformed input.
ReportFiles WriteReport(const std::string& dir);

/// For `hils run --all`: writes a report for every results folder (one holding timeseries.csv and
/// summary.json) up to two levels below root, then root/index.html with one KPI row and a
/// relative link per folder. Returns the index path; throws if no results folder is found.
std::string WriteIndex(const std::string& root);

}  // namespace hils::sim
