#include "sim/results/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "config/loader/json_reader.h"
#include "sim/results/kpi.h"
#include "sim/results/recorder.h"
#include "sim/scenario.h"

namespace hils::sim {
namespace {

namespace fs = std::filesystem;

// `# key: value` lines of a timeseries.csv.
std::vector<std::pair<std::string, std::string>> CsvMetadata(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] != '#') {
      if (!line.empty()) break;
      continue;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto trim = [](std::string s) {
      const size_t a = s.find_first_not_of(" \t#");
      const size_t b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    out.emplace_back(trim(line.substr(0, colon)), trim(line.substr(colon + 1)));
  }
  return out;
}

struct Data {
  std::vector<double> t_s, heave_m, roll_deg, pitch_deg, depth_m, velocity_mps, target_m,
      tension_kN, valve_pct;
  std::vector<double> fault;  // the `fault` bit mask per row; empty without that column
};

Data LoadData(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error(fmt::format("{}: missing", path));
  Data d;
  const std::pair<const char*, std::vector<double>*> cols[] = {
      {"t_s", &d.t_s},
      {"vessel_heave_m", &d.heave_m},
      {"vessel_roll_deg", &d.roll_deg},
      {"vessel_pitch_deg", &d.pitch_deg},
      {"manifold_depth_m", &d.depth_m},
      {"manifold_velocity_mps", &d.velocity_mps},
      {"target_depth_m", &d.target_m},
      {"rope_tension_kN", &d.tension_kN},
      {"valve_cmd_pct", &d.valve_pct},
      {"fault", &d.fault}};  // optional: the last
  std::vector<std::string> names;
  for (const auto& c : cols) names.push_back(c.first);
  std::vector<std::vector<double>> read = ReadTimeseriesColumns(path, names);
  for (size_t i = 0; i < names.size(); ++i) {
    const bool optional = i + 1 == names.size();
    if (read[i].empty() && !optional) {
      // Absent, or present with no data row: say which.
      if (read[0].empty())
        throw std::runtime_error(fmt::format("{}: fewer than 2 data rows", path));
      throw std::runtime_error(fmt::format("{}: no column '{}'", path, names[i]));
    }
    *cols[i].second = std::move(read[i]);
  }
  if (d.t_s.size() < 2) throw std::runtime_error(fmt::format("{}: fewer than 2 data rows", path));
  return d;
}

// ---- SVG plotting ----

struct Series {
  std::string label;
  std::string color;
  const std::vector<double>* x;
  std::vector<double> y;
  bool dashed = false;
};

struct Panel {
  std::string title;
  std::string y_label;
  std::vector<Series> series;
  double marker_x = std::numeric_limits<double>::quiet_NaN();  // evaluation window start
};

// Scripted faults' active intervals, shaded on every panel; empty without a `fault` column.
struct FaultBand {
  int index;  // faults[index] of the scenario
  double t0, t1;
};
struct FaultShading {
  std::vector<FaultBand> bands;
  std::vector<std::pair<int, std::string>> legend;  // index, "fault i: description"
};

const char* FaultColor(int index) {
  // Not the series' colours (blue, red, green, purple, orange, grey).
  static const char* const kColors[] = {"#e6ab02", "#e7298a", "#1b9e77",
                                        "#a6761d", "#7570b3", "#666666"};
  return kColors[index % 6];
}

// Ticks at 1/2/5 x 10^n covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target) {
  const double span = hi - lo;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
    ticks.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  return ticks;
}

std::string TickLabel(double v) { return fmt::format("{:g}", std::round(v * 1e6) / 1e6); }

constexpr double kWidth = 900, kPanelHeight = 250, kLeft = 70, kRight = 20, kTop = 30, kBottom = 45;

std::string RenderPanel(const Panel& p, double y0, const std::string& x_label,
                        const FaultShading& shade) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  std::vector<std::vector<std::pair<double, double>>> pts;
  for (const auto& s : p.series) {
    pts.push_back(Decimate(*s.x, s.y, kMaxPointsPerSeries));
    for (const auto& [x, y] : pts.back()) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (xmax - xmin < 1e-12) xmax = xmin + 1;
  if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
  const double pad = 0.05 * (ymax - ymin);
  ymin -= pad, ymax += pad;
  const double pw = kWidth - kLeft - kRight, ph = kPanelHeight - kTop - kBottom;
  const double top = y0 + kTop;
  auto sx = [&](double x) { return kLeft + (x - xmin) / (xmax - xmin) * pw; };
  auto sy = [&](double y) { return top + (ymax - y) / (ymax - ymin) * ph; };
  std::string o;
  o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">{}</text>\n", kLeft, y0 + 18,
                   HtmlEscape(p.title));
  o += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" class=\"frame\"/>\n",
      kLeft, top, pw, ph);
  for (const FaultBand& b : shade.bands) {
    const double a = std::max(b.t0, xmin), e = std::min(b.t1, xmax);
    if (!(e > a)) continue;
    const auto it = std::find_if(shade.legend.begin(), shade.legend.end(),
                                 [&](const auto& l) { return l.first == b.index; });
    o += fmt::format(
        "<rect class=\"fault\" data-fault=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
        "height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.15\"><title>{}</title></rect>\n",
        b.index, sx(a), top, sx(e) - sx(a), ph, FaultColor(b.index),
        HtmlEscape(it == shade.legend.end() ? fmt::format("fault {}", b.index) : it->second));
  }
  for (double v : NiceTicks(xmin, xmax, 8)) {
    const double X = sx(v);
    o += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" class=\"grid\"/>"
        "<text x=\"{0:.1f}\" y=\"{3:.1f}\" class=\"tick\" text-anchor=\"middle\">{4}</text>\n",
        X, top, top + ph, top + ph + 15, TickLabel(v));
  }
  for (double v : NiceTicks(ymin, ymax, 5)) {
    const double Y = sy(v);
    o += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" class=\"grid\"/>"
        "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"tick\" text-anchor=\"end\">{5}</text>\n",
        kLeft, Y, kLeft + pw, kLeft - 5, Y + 4, TickLabel(v));
  }
  o += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"label\" text-anchor=\"middle\">{}</text>\n",
      kLeft + pw / 2, top + ph + 35, HtmlEscape(x_label));
  o += fmt::format(
      "<text transform=\"translate({:.1f},{:.1f}) rotate(-90)\" class=\"label\" "
      "text-anchor=\"middle\">{}</text>\n",
      18.0, top + ph / 2, HtmlEscape(p.y_label));
  if (std::isfinite(p.marker_x) && p.marker_x > xmin && p.marker_x < xmax) {
    o += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#2ca02c\" "
        "stroke-dasharray=\"3,3\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"tick\">"
        "evaluation &#8594;</text>\n",
        sx(p.marker_x), top, top + ph, sx(p.marker_x) + 4, top + ph - 6);
  }
  // 230 px wide, wider for a long fault description (about 6.5 px a character at 12 px).
  double lw = 230;
  for (const auto& l : shade.legend)
    lw = std::min(pw - 10, std::max(lw, std::ceil(6.5 * l.second.size() + 40)));
  const double lx = kLeft + pw - lw - 5;
  std::string legend = fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.0f}\" height=\"{:.1f}\" fill=\"#fff\" "
      "fill-opacity=\"0.85\" stroke=\"#999\" stroke-width=\"0.5\"/>\n",
      lx - 5, top + 4, lw, 16.0 * (p.series.size() + shade.legend.size()) + 6);
  for (size_t i = 0; i < p.series.size(); ++i) {
    const Series& s = p.series[i];
    std::string points;
    points.reserve(pts[i].size() * 14);
    for (const auto& [x, y] : pts[i]) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      points += fmt::format("{:.1f},{:.1f} ", sx(x), sy(y));
    }
    o += fmt::format(
        "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\"{} points=\"{}\"/>\n", s.color,
        s.dashed ? " stroke-dasharray=\"6,3\"" : "", points);
    const double ly = top + 14 + 16 * i;
    legend += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"2\"{}/><text x=\"{:.1f}\" y=\"{:.1f}\" class=\"legend\">{}</text>\n",
        lx, ly, lx + 25, ly, s.color, s.dashed ? " stroke-dasharray=\"6,3\"" : "", lx + 30, ly + 4,
        HtmlEscape(s.label));
  }
  for (size_t j = 0; j < shade.legend.size(); ++j) {
    const double ly = top + 14 + 16 * (p.series.size() + j);
    legend += fmt::format(
        "<rect class=\"fault-key\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"25\" height=\"10\" "
        "fill=\"{}\" fill-opacity=\"0.35\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
        "class=\"legend\">{}</text>\n",
        lx, ly - 5, FaultColor(shade.legend[j].first), lx + 30, ly + 4,
        HtmlEscape(shade.legend[j].second));
  }
  return o + legend;
}

// One <svg> element (no XML prolog) holding the panels stacked vertically.
// Inline in HTML the SVG namespace is implied, so `standalone` alone adds xmlns.
std::string RenderFigure(const std::vector<Panel>& panels, const std::string& x_label,
                         bool standalone, const FaultShading& shade) {
  const double h = kPanelHeight * panels.size();
  std::string o = fmt::format(
      "<svg{2} width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\">\n"
      "<style>.frame{{fill:#fff;stroke:#333}}.grid{{stroke:#ddd;stroke-width:0.6}}"
      ".tick{{font-size:11px;fill:#333}}.label{{font-size:12px;fill:#000}}"
      ".title{{font-size:14px;font-weight:bold}}.legend{{font-size:12px}}</style>\n",
      kWidth, h, standalone ? " xmlns=\"http://www.w3.org/2000/svg\"" : "");
  for (size_t i = 0; i < panels.size(); ++i)
    o += RenderPanel(panels[i], kPanelHeight * i, x_label, shade);
  o += "</svg>\n";
  return o;
}

std::vector<double> Diff(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> o(a.size());
  for (size_t i = 0; i < a.size(); ++i) o[i] = a[i] - b[i];
  return o;
}

// d(target)/dt by central differences: the lowering reference speed.
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = t.size();
  std::vector<double> o(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
    if (t[b] > t[a]) o[i] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return o;
}

std::string Fmt4(double v) { return std::isfinite(v) ? fmt::format("{:.4f}", v) : "-"; }

double Num(const SummaryJson& s, const std::string& k) {
  auto it = s.numbers.find(k);
  return it == s.numbers.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

bool IsTimingKey(const std::string& k) {
  for (const char* w : {"latency", "jitter", "scan", "late", "lockstep", "cycle", "overrun"})
    if (k.find(w) != std::string::npos) return true;
  return false;
}

}  // namespace

std::string HtmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string HtmlPageHead(const std::string& title) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>body{{font-family:sans-serif;margin:2em;max-width:960px}}"
      "table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:3px 8px}}"
      "th{{background:#eee;text-align:left}}td.kpi{{text-align:right;font-family:monospace}}"
      "figure{{margin:1em 0}}pre{{background:#f6f6f6;padding:1em;overflow:auto;font-size:12px}}"
      "</style>\n</head><body>\n",
      HtmlEscape(title));
}

SummaryJson ReadSummaryJson(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error(fmt::format("{}: missing", path));
  std::string error;
  const std::optional<config::JsonValue> doc = config::ParseJson(ReadTextFile(path), &error);
  if (!doc) throw std::runtime_error(fmt::format("{}: {}", path, error));
  if (!doc->is_object()) throw std::runtime_error(fmt::format("{}: not a JSON object", path));
  // Scalars as text: strings as they are, the rest as JSON spells them.
  const auto text = [](const config::JsonValue& v) -> std::string {
    switch (v.kind) {
      case config::JsonValue::Kind::kString:
        return v.string;
      case config::JsonValue::Kind::kNumber:
        return fmt::format("{}", v.number);
      case config::JsonValue::Kind::kBool:
        return v.boolean ? "true" : "false";
      default:
        return "null";
    }
  };
  SummaryJson out;
  for (const auto& [key, v] : doc->object) {
    switch (v.kind) {
      case config::JsonValue::Kind::kObject:  // "metadata": {...}; other objects as "key.member"
        for (const auto& [k, m] : v.object)
          out.metadata[key == "metadata" ? k : key + "." + k] = text(m);
        break;
      case config::JsonValue::Kind::kString:
        out.metadata[key] = v.string;
        break;
      case config::JsonValue::Kind::kBool:
        out.flags[key] = v.boolean;
        break;
      case config::JsonValue::Kind::kNull:
        out.numbers[key] = std::numeric_limits<double>::quiet_NaN();
        break;
      case config::JsonValue::Kind::kNumber:
        out.numbers[key] = v.number;
        break;
      case config::JsonValue::Kind::kArray:  // only "faults" (docs/faults.md); others skipped
        if (key != "faults") break;
        for (const config::JsonValue& f : v.array) {
          if (!f.is_object())
            throw std::runtime_error(fmt::format("{}: faults: an entry is not an object", path));
          const auto str = [&](const char* k) {
            const config::JsonValue* m = f.Get(k);
            return m && m->is_string() ? m->string : std::string();
          };
          const auto num = [&](const char* k) {
            const config::JsonValue* m = f.Get(k);
            return m && m->is_number() ? m->number : std::numeric_limits<double>::quiet_NaN();
          };
          FaultReport r;
          r.kind = str("kind");
          r.signal = str("signal");
          r.description = str("description");
          r.at_s = num("at_s");
          r.duration_s = num("duration_s");
          r.value = num("value");
          r.reaction = str("reaction");
          r.reaction_t_s = num("reaction_t_s");
          out.faults.push_back(std::move(r));
        }
        break;
    }
  }
  return out;
}

std::vector<std::pair<double, double>> Decimate(const std::vector<double>& x,
                                                const std::vector<double>& y, size_t max_points) {
  const size_t n = std::min(x.size(), y.size());
  std::vector<std::pair<double, double>> o;
  if (n <= max_points) {
    for (size_t i = 0; i < n; ++i) o.emplace_back(x[i], y[i]);
    return o;
  }
  const size_t buckets = std::max<size_t>(1, max_points / 2);
  o.reserve(2 * buckets);
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    if (lo >= hi) continue;
    size_t imin = lo, imax = lo;
    for (size_t i = lo; i < hi; ++i) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    const size_t first = std::min(imin, imax), second = std::max(imin, imax);
    o.emplace_back(x[first], y[first]);
    if (second != first) o.emplace_back(x[second], y[second]);
  }
  return o;
}

std::vector<std::pair<double, double>> FaultIntervals(const std::vector<double>& t,
                                                      const std::vector<double>& mask, int bit) {
  std::vector<std::pair<double, double>> o;
  const size_t n = std::min(t.size(), mask.size());
  const auto set = [&](size_t i) {
    return std::isfinite(mask[i]) && mask[i] >= 0 && mask[i] < 4294967296.0 &&
           ((static_cast<uint64_t>(mask[i]) >> bit) & 1u) != 0;
  };
  for (size_t i = 0; i < n;) {
    if (!set(i)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && set(j)) ++j;
    o.emplace_back(t[i], j < n ? t[j] : t[n - 1]);
    i = j;
  }
  return o;
}

// Long (about 220 lines) on purpose: it reads and checks every input first, then writes the page
// top to bottom in document order (KPI table, figures, scenario, metadata, timing).
ReportFiles WriteReport(const std::string& dir) {
  if (!fs::is_directory(dir))
    throw std::runtime_error(fmt::format("{}: not a results folder (does not exist)", dir));
  // Read and validate everything before writing anything.
  const std::string csv = dir + "/timeseries.csv";
  const Data d = LoadData(csv);
  const SummaryJson sum = ReadSummaryJson(dir + "/summary.json");
  const auto csv_meta = CsvMetadata(csv);

  ReportFiles files;
  std::optional<Data> base;
  std::optional<SummaryJson> base_sum;
  for (const fs::path& cand : {fs::path(dir) / "uncontrolled", fs::path(dir) / ".." / "none"}) {
    if (fs::exists(cand / "timeseries.csv") &&
        !fs::equivalent(fs::weakly_canonical(cand), fs::weakly_canonical(dir))) {
      base = LoadData((cand / "timeseries.csv").string());
      if (fs::exists(cand / "summary.json"))
        base_sum = ReadSummaryJson((cand / "summary.json").string());
      files.uncontrolled_dir = fs::weakly_canonical(cand).string();
      break;
    }
  }

  auto meta = [&](const std::string& k) {
    auto it = sum.metadata.find(k);
    return it == sum.metadata.end() ? std::string() : it->second;
  };
  const std::string case_name = meta("scenario");
  const bool lowering = sum.flags.count("lowering") && sum.flags.at("lowering");
  const std::string x_label = "time t [s]";

  // Scripted faults: bands from this run's `fault` column, descriptions from summary.json.
  FaultShading shade;
  std::vector<std::vector<std::pair<double, double>>> intervals;  // per fault index
  if (!d.fault.empty()) {
    for (int bit = 0; bit < 32; ++bit) {
      auto iv = FaultIntervals(d.t_s, d.fault, bit);
      if (iv.empty()) continue;
      if (intervals.size() <= static_cast<size_t>(bit)) intervals.resize(bit + 1);
      intervals[bit] = iv;
      for (const auto& [a, b] : iv) shade.bands.push_back({bit, a, b});
      const std::string desc = static_cast<size_t>(bit) < sum.faults.size()
                                   ? sum.faults[bit].description
                                   : fmt::format("faults[{}]", bit);
      shade.legend.emplace_back(bit, fmt::format("fault {}: {}", bit, desc));
    }
  }

  // Figures.
  std::vector<std::pair<std::string, std::vector<Panel>>> figs;  // file name, panels
  figs.emplace_back(
      "fig_vessel_motion.svg",
      std::vector<Panel>{
          {"Vessel heave", "heave [m]", {{"heave", "#1f77b4", &d.t_s, d.heave_m}}},
          {"Vessel roll", "roll [deg]", {{"roll", "#d62728", &d.t_s, d.roll_deg}}},
          {"Vessel pitch", "pitch [deg]", {{"pitch", "#2ca02c", &d.t_s, d.pitch_deg}}}});
  Panel depth{"Manifold depth error (depth - target)", "depth error [m]", {}};
  depth.marker_x = Num(sum, "evaluation_start_s");
  if (base)
    depth.series.push_back(
        {"uncontrolled", "#999999", &base->t_s, Diff(base->depth_m, base->target_m), true});
  depth.series.push_back(
      {"controlled (" + (meta("controller").empty() ? "run" : meta("controller")) + ")", "#1f77b4",
       &d.t_s, Diff(d.depth_m, d.target_m)});
  figs.emplace_back("fig_depth_error.svg", std::vector<Panel>{depth});
  Panel vel{lowering ? "Manifold lowering velocity vs reference"
                     : "Manifold velocity vs reference (no lowering in this case)",
            "velocity, + down [m/s]",
            {}};
  vel.marker_x = depth.marker_x;
  if (base) vel.series.push_back({"uncontrolled", "#999999", &base->t_s, base->velocity_mps, true});
  vel.series.push_back({"controlled", "#1f77b4", &d.t_s, d.velocity_mps});
  vel.series.push_back(
      {"reference d(target)/dt", "#d62728", &d.t_s, Derivative(d.t_s, d.target_m)});
  figs.emplace_back("fig_velocity.svg", std::vector<Panel>{vel});
  figs.emplace_back(
      "fig_tension_valve.svg",
      std::vector<Panel>{
          {"Rope tension", "tension [kN]", {{"tension", "#9467bd", &d.t_s, d.tension_kN}}},
          {"Valve command",
           "valve cmd [%] (+ pay out)",
           {{"valve_cmd", "#ff7f0e", &d.t_s, d.valve_pct}}}});

  // HTML.
  std::string h = HtmlPageHead("AHC-HILS report: " + case_name);
  h += fmt::format("<h1>AHC-HILS results: {}</h1>\n", HtmlEscape(case_name));
  h += fmt::format(
      "<p>Controller: <b>{}</b>; evaluation window t &ge; {} s; {} rows; "
      "uncontrolled baseline: {}.</p>\n",
      HtmlEscape(meta("controller")), Fmt4(Num(sum, "evaluation_start_s")), d.t_s.size(),
      base ? HtmlEscape(files.uncontrolled_dir) : "none found");

  // KPI table.
  const PaperKpi paper = PaperFigures(case_name);
  auto opt = [](std::optional<double> v) {
    return v ? fmt::format("{:.2f}", *v) : std::string("-");
  };
  // Both windows of the one KPI accumulator (sim::AddKpiSample): the evaluation window, which the
  // paper's steady-state figures compare with, and the whole record, start transient included.
  const std::string window = fmt::format("t &ge; {:g} s", Num(sum, "evaluation_start_s"));
  h += "<h2>Key performance indicators</h2>\n<table id=\"kpi\">\n"
       "<tr><th>KPI</th><th>this run</th><th>uncontrolled (this bench)</th>"
       "<th>paper, with AHC</th><th>paper, without AHC</th></tr>\n";
  auto row = [&](const std::string& key, const std::string& label, const std::string& paper_off) {
    h += fmt::format(
        "<tr><td>{}</td><td class=\"kpi\" id=\"{}\">{}</td><td class=\"kpi\" "
        "id=\"uncontrolled_{}\">{}</td><td class=\"kpi\">-</td>"
        "<td class=\"kpi\" id=\"paper_uncontrolled_{}\">{}</td></tr>\n",
        label, key, Fmt4(Num(sum, key)), key, base_sum ? Fmt4(Num(*base_sum, key)) : "-", key,
        paper_off);
  };
  row("depth_error_peak_m", "depth error peak, " + window + " [m]", opt(paper.uncontrolled_peak_m));
  row("depth_error_rms_m", "depth error RMS, " + window + " [m]", "-");
  row("velocity_error_peak_mps", "velocity error peak, " + window + " [m/s]", "-");
  row("velocity_error_rms_mps", "velocity error RMS, " + window + " [m/s]", "-");
  row("depth_error_peak_whole_m", "depth error peak, whole record [m]", "-");
  row("depth_error_rms_whole_m", "depth error RMS, whole record [m]", "-");
  row("velocity_error_peak_whole_mps", "velocity error peak, whole record [m/s]", "-");
  row("velocity_error_rms_whole_mps", "velocity error RMS, whole record [m/s]", "-");
  row("rope_tension_peak_kN", "rope tension peak, " + window + " [kN]", "-");
  row("rope_slack_events", "rope slack events (T &le; 0), " + window, "-");
  const std::string red_key = lowering ? "velocity_error_peak_mps" : "depth_error_peak_m";
  const std::string red_whole_key =
      lowering ? "velocity_error_peak_whole_mps" : "depth_error_peak_whole_m";
  const auto reduction = [&](const std::string& key) {
    return base_sum && Num(*base_sum, key) > 0 && std::isfinite(Num(sum, key))
               ? fmt::format("{:.2f}", 100.0 * (1.0 - Num(sum, key) / Num(*base_sum, key)))
               : std::string("-");
  };
  const char* what = lowering ? "velocity error" : "heave (depth error)";
  h += fmt::format(
      "<tr><td>{} peak reduction, {} [%]</td><td class=\"kpi\" id=\"reduction_pct\">{}</td>"
      "<td class=\"kpi\">-</td><td class=\"kpi\" id=\"paper_reduction_pct\">{}</td>"
      "<td class=\"kpi\">-</td></tr>\n",
      what, window, reduction(red_key), opt(paper.reduction_pct));
  h += fmt::format(
      "<tr><td>{} peak reduction, whole record [%]</td>"
      "<td class=\"kpi\" id=\"reduction_whole_pct\">{}</td><td class=\"kpi\">-</td>"
      "<td class=\"kpi\">-</td><td class=\"kpi\">-</td></tr>\n</table>\n",
      what, reduction(red_whole_key));
  h += "<p>- : not evaluated (no plant step in that window), or no figure.</p>\n";
  h += "<p>Paper: Zhao, Roh &amp; Ham, AHC on an OSV using HILS (Tables 2 and 3).</p>\n";

  // Scripted faults (only with a `fault` column or summary.json "faults": else nothing changes).
  if (!d.fault.empty() || !sum.faults.empty()) {
    h += "<h2>Scripted faults</h2>\n<p>Each fault's active intervals (timeseries.csv column "
         "<code>fault</code>) are shaded in every figure; the first reaction is the gateway's "
         "(summary.json): safe state, or the PLC writing valve_cmd 0.</p>\n<table id=\"faults\">\n"
         "<tr><th>#</th><th>fault</th><th>active (timeseries.csv) [s]</th>"
         "<th>first reaction</th><th>at t [s]</th><th>after start [s]</th></tr>\n";
    const size_t n = std::max(sum.faults.size(), intervals.size());
    for (size_t i = 0; i < n; ++i) {
      const FaultReport* f = i < sum.faults.size() ? &sum.faults[i] : nullptr;
      std::string active;
      if (i < intervals.size())
        for (const auto& [a, b] : intervals[i])
          active += fmt::format("{}{:.3f}-{:.3f}", active.empty() ? "" : ", ", a, b);
      if (active.empty()) active = d.fault.empty() ? "-" : "never";
      const auto t3 = [](double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : "-"; };
      h += fmt::format(
          "<tr id=\"fault_{0}\"><td>{0}</td><td>{1}</td><td>{2}</td>"
          "<td id=\"fault_{0}_reaction\">{3}</td><td class=\"kpi\">{4}</td>"
          "<td class=\"kpi\">{5}</td></tr>\n",
          i, HtmlEscape(f ? f->description : fmt::format("faults[{}] (not in summary.json)", i)),
          active, f ? (f->reaction.empty() ? "none" : HtmlEscape(f->reaction)) : "-",
          f ? t3(f->reaction_t_s) : "-", f ? t3(f->reaction_t_s - f->at_s) : "-");
    }
    h += "</table>\n";
  }

  // Timing (latency/jitter) and other extras.
  const std::vector<std::string> standard = {"evaluation_start_s",
                                             "duration_s",
                                             "depth_error_peak_m",
                                             "depth_error_rms_m",
                                             "velocity_error_peak_mps",
                                             "velocity_error_rms_mps",
                                             "evaluated_samples",
                                             "depth_error_peak_whole_m",
                                             "depth_error_rms_whole_m",
                                             "velocity_error_peak_whole_mps",
                                             "velocity_error_rms_whole_mps",
                                             "whole_record_samples",
                                             "rope_tension_peak_kN",
                                             "rope_slack_events"};
  std::string timing, other;
  for (const auto& [k, v] : sum.numbers) {
    if (std::find(standard.begin(), standard.end(), k) != standard.end()) continue;
    const std::string r =
        fmt::format("<tr><td>{}</td><td class=\"kpi\">{}</td></tr>\n", HtmlEscape(k),
                    std::isfinite(v) ? fmt::format("{:.6g}", v) : "-");
    (IsTimingKey(k) ? timing : other) += r;
  }
  h += "<h2>Loop latency and scan jitter</h2>\n";
  h += timing.empty() ? "<p>No latency/jitter statistics in summary.json (offline run).</p>\n"
                      : "<table id=\"timing\">\n<tr><th>statistic</th><th>value</th></tr>\n" +
                            timing + "</table>\n";
  if (!other.empty())
    h += "<h2>Run statistics</h2>\n<table>\n<tr><th>key</th><th>value</th></tr>\n" + other +
         "</table>\n";

  // Figures.
  const char* captions[] = {
      "Vessel heave, roll and pitch (cf. paper Figs. 18-20, 25)",
      "Manifold depth error, controlled vs uncontrolled (cf. Figs. 21-23, 26)",
      "Manifold velocity vs lowering reference (cf. Figs. 27-30)",
      "Rope tension and winch valve command"};
  h += "<h2>Figures</h2>\n";
  for (size_t i = 0; i < figs.size(); ++i)
    h += fmt::format("<figure>\n{}<figcaption>Fig. {}: {} ({})</figcaption>\n</figure>\n",
                     RenderFigure(figs[i].second, x_label, false, shade), i + 1, captions[i],
                     figs[i].first);

  // Metadata and scenario parameters.
  h += "<h2>Run metadata</h2>\n<table id=\"metadata\">\n<tr><th>key</th><th>value</th></tr>\n";
  for (const auto& [k, v] : sum.metadata)
    h += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", HtmlEscape(k), HtmlEscape(v));
  for (const auto& [k, v] : sum.flags)
    h += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", HtmlEscape(k), v ? "true" : "false");
  for (const auto& [k, v] : csv_meta)
    if (!sum.metadata.count(k))
      h += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", HtmlEscape(k), HtmlEscape(v));
  h += "</table>\n";
  // A relative scenario_file is the working directory's, else the results folder's (hils sweep
  // writes each case's resolved scenario.yaml beside its results).
  std::string scen = meta("scenario_file");
  if (!scen.empty() && !fs::exists(scen) && fs::path(scen).is_relative() &&
      fs::exists(fs::path(dir) / scen))
    scen = (fs::path(dir) / scen).string();
  if (!scen.empty() && fs::exists(scen)) {
    // Resolved (docs/scenarios.md): an overlay's `base:` chain and every value the readers use,
    // so the page states the whole scenario; the file verbatim if it no longer loads.
    std::string text, how = "resolved";
    try {
      ScenarioText st;
      LoadScenario(scen, &st);
      text = st.resolved;
    } catch (const std::exception&) {
      text = ReadTextFile(scen);
      how = "verbatim: it does not load now";
    }
    h += fmt::format("<h2>Scenario parameters ({}, {})</h2>\n<pre id=\"scenario\">{}</pre>\n",
                     HtmlEscape(scen), how, HtmlEscape(text));
  }
  h += "</body></html>\n";

  for (const auto& [name, panels] : figs) {
    const std::string p = dir + "/" + name;
    WriteFileAtomic(p, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" +
                           RenderFigure(panels, x_label, true, shade));
    files.figure_paths.push_back(p);
  }
  files.html_path = dir + "/report.html";
  WriteFileAtomic(files.html_path, h);
  return files;
}

std::string WriteIndex(const std::string& root) {
  if (!fs::is_directory(root))
    throw std::runtime_error(fmt::format("{}: not a folder (does not exist)", root));
  std::vector<fs::path> dirs;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it.depth() >= 1) it.disable_recursion_pending();
    if (it->is_directory() && fs::exists(it->path() / "timeseries.csv") &&
        fs::exists(it->path() / "summary.json"))
      dirs.push_back(it->path());
  }
  if (dirs.empty())
    throw std::runtime_error(
        fmt::format("{}: no results folders (timeseries.csv + summary.json)", root));
  std::sort(dirs.begin(), dirs.end());
  std::string rows;
  for (const auto& d : dirs) {
    WriteReport(d.string());
    const SummaryJson s = ReadSummaryJson((d / "summary.json").string());
    const auto m = [&](const char* k) {
      auto it = s.metadata.find(k);
      return it == s.metadata.end() ? std::string("?") : it->second;
    };
    const PaperKpi paper = PaperFigures(m("scenario"));
    const std::string rel = fs::relative(d, root).generic_string();
    rows += fmt::format(
        "<tr><td><a href=\"{0}/report.html\">{0}</a></td><td>{1}</td><td>{2}</td>"
        "<td class=\"kpi\">{3}</td><td class=\"kpi\">{4}</td><td class=\"kpi\">{5}</td>"
        "<td class=\"kpi\">{6}</td><td class=\"kpi\">{7}</td></tr>\n",
        HtmlEscape(rel), HtmlEscape(m("scenario")), HtmlEscape(m("controller")),
        Fmt4(Num(s, "depth_error_peak_m")), Fmt4(Num(s, "velocity_error_peak_mps")),
        Fmt4(Num(s, "depth_error_peak_whole_m")),
        paper.uncontrolled_peak_m ? fmt::format("{:.2f}", *paper.uncontrolled_peak_m) : "-",
        paper.reduction_pct ? fmt::format("{:.2f}", *paper.reduction_pct) : "-");
  }
  // hils run --all: per case folder, the PLC run on ideal instruments beside its realistic-sensor
  // twin (<plc>_realistic), both against the case's uncontrolled run (none).
  std::string pairs;
  for (const auto& d : dirs) {
    const std::string leaf = d.filename().string();
    if (!leaf.ends_with("_realistic")) continue;
    const fs::path ideal = d.parent_path() / leaf.substr(0, leaf.size() - 10);
    const fs::path none = d.parent_path() / "none";
    if (!fs::exists(ideal / "summary.json") || !fs::exists(none / "summary.json")) continue;
    const SummaryJson r = ReadSummaryJson((d / "summary.json").string());
    const SummaryJson i = ReadSummaryJson((ideal / "summary.json").string());
    const SummaryJson n = ReadSummaryJson((none / "summary.json").string());
    const bool low = n.flags.count("lowering") && n.flags.at("lowering");
    const char* key = low ? "velocity_error_peak_mps" : "depth_error_peak_m";
    const auto red = [&](const SummaryJson& x) {
      const double v = ReductionPct(Num(x, key), Num(n, key));
      return std::isfinite(v) ? fmt::format("{:.2f}", v) : std::string("not evaluated");
    };
    pairs += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"kpi\">{}</td><td class=\"kpi\">{}</td>"
        "<td class=\"kpi\">{}</td><td class=\"kpi\">{}</td><td class=\"kpi\">{}</td></tr>\n",
        HtmlEscape(fs::relative(d.parent_path(), root).generic_string()),
        low ? "lowering velocity [m/s]" : "depth [m]", Fmt4(Num(n, key)), Fmt4(Num(i, key)), red(i),
        Fmt4(Num(r, key)), red(r));
  }
  if (!pairs.empty()) {
    pairs =
        "<h2>Ideal and realistic instruments</h2>\n<p>The same PLC program on ideal sensors and "
        "on the case's realistic-sensor twin (config/scenarios/realistic/, docs/sensors.md), "
        "evaluation window, reductions against the same case uncontrolled.</p>\n"
        "<table id=\"realistic\">\n<tr><th>case</th><th>error</th><th>uncontrolled peak</th>"
        "<th>ideal peak</th><th>ideal reduction [%]</th><th>realistic peak</th>"
        "<th>realistic reduction [%]</th></tr>\n" +
        pairs + "</table>\n";
  }
  const std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      "<title>AHC-HILS results index</title>\n<style>body{font-family:sans-serif;margin:2em}"
      "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px}"
      "th{background:#eee}td.kpi{text-align:right;font-family:monospace}</style>\n</head><body>\n"
      "<h1>AHC-HILS results: all cases</h1>\n<table id=\"index\">\n<tr><th>results</th>"
      "<th>case</th><th>controller</th><th>depth error peak, evaluation window [m]</th>"
      "<th>velocity error peak, evaluation window [m/s]</th>"
      "<th>depth error peak, whole record [m]</th><th>paper uncontrolled peak [m]</th>"
      "<th>paper reduction [%]</th></tr>\n" +
      rows + "</table>\n" + pairs + "</body></html>\n";
  const std::string path = root + "/index.html";
  WriteFileAtomic(path, h);
  return path;
}

}  // namespace hils::sim
