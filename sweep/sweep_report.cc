#include "sweep/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/results/recorder.h"
#include "sim/results/report.h"

namespace hils::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string Cell(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }
std::string Short(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "-"; }

std::string Value(const std::vector<std::pair<std::string, std::string>>& values,
                  const std::string& key) {
  for (const auto& [k, v] : values)
    if (k == key) return v;
  return "";
}

double Number(const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' ? x : kNaN;
}

// The distinct values of `key` over the sea states, in order of first appearance.
std::vector<std::string> Distinct(const std::vector<SeaState>& states, const std::string& key) {
  std::vector<std::string> out;
  for (const SeaState& s : states) {
    const std::string v = Value(s.values, key);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  return out;
}

// The criterion bound on a KPI, when the spec states one (the colour scale's midpoint).
std::optional<double> Bound(const Criteria& c, const std::string& kpi) {
  if (kpi == "depth_error_peak_m") return c.depth_error_peak_m;
  if (kpi == "velocity_error_peak_mps") return c.velocity_error_peak_mps;
  if (kpi == "rope_tension_peak_kN") return c.tension_max_kN;
  return std::nullopt;
}

// Green (0) -> yellow (0.5) -> red (1).
std::string Colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double a[3] = {26, 152, 80}, b[3] = {254, 224, 139}, c[3] = {215, 48, 39};
  double rgb[3];
  for (int i = 0; i < 3; ++i)
    rgb[i] = t < 0.5 ? a[i] + (b[i] - a[i]) * 2 * t : b[i] + (c[i] - b[i]) * (2 * t - 1);
  return fmt::format("#{:02x}{:02x}{:02x}", static_cast<int>(rgb[0]), static_cast<int>(rgb[1]),
                     static_cast<int>(rgb[2]));
}

const char* Mark(Verdict v) {
  switch (v) {
    case Verdict::kOperable:
      return "&#10003;";  // check mark
    case Verdict::kNotOperable:
      return "&#10007;";  // cross
    case Verdict::kUnknown:
      return "?";
  }
  return "?";
}

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kOperable:
      return "operable";
    case Verdict::kNotOperable:
      return "not operable";
    case Verdict::kUnknown:
      return "unknown";
  }
  return "?";
}

std::string PanelTitle(const Layout& l, const std::vector<std::pair<std::string, std::string>>& v) {
  std::string t;
  for (const std::string& k : l.panel_keys) t += (t.empty() ? "" : ", ") + k + " = " + Value(v, k);
  return t.empty() ? "all sea states" : t;
}

struct Panel {
  std::string title;
  std::vector<const SeaState*> states;
};

std::vector<Panel> Panels(const Layout& l, const std::vector<SeaState>& states) {
  std::vector<Panel> out;
  for (const SeaState& s : states) {
    const std::string title = PanelTitle(l, s.values);
    auto it =
        std::find_if(out.begin(), out.end(), [&](const Panel& p) { return p.title == title; });
    if (it == out.end()) {
      out.push_back({title, {}});
      it = out.end() - 1;
    }
    it->states.push_back(&s);
  }
  return out;
}

// One panel's heat map: x across, y up (the highest value at the top), each cell coloured by the
// KPI's maximum across seeds, its mean beside it, and the verdict's mark; a thick line over each
// column's limiting cell.
std::string HeatMap(const Layout& l, const Panel& p, const std::string& kpi,
                    const std::optional<double>& bound, double lo, double hi) {
  std::vector<std::string> xs, ys;
  for (const SeaState* s : p.states) {
    const std::string x = Value(s->values, l.x_key), y = Value(s->values, l.y_key);
    if (std::find(xs.begin(), xs.end(), x) == xs.end()) xs.push_back(x);
    if (std::find(ys.begin(), ys.end(), y) == ys.end()) ys.push_back(y);
  }
  std::sort(ys.begin(), ys.end(), [](const std::string& a, const std::string& b) {
    return Number(a) > Number(b);  // highest at the top
  });
  const double cw = 64, ch = 40, left = 70, top = 30, bottom = 45;
  const double w = left + cw * xs.size() + 20, h = top + ch * ys.size() + bottom;
  std::string o = fmt::format(
      "<svg width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\" class=\"heatmap\">\n"
      "<style>.v{{font-size:12px;font-weight:bold}}.m{{font-size:10px}}.k{{font-size:13px}}"
      ".tick{{font-size:11px;fill:#333}}.label{{font-size:12px}}"
      ".title{{font-size:14px;font-weight:bold}}</style>\n"
      "<text x=\"{2:.0f}\" y=\"18\" class=\"title\">{3}</text>\n",
      w, h, left, sim::HtmlEscape(p.title));
  for (size_t j = 0; j < xs.size(); ++j) {
    o += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"tick\" text-anchor=\"middle\">{}</text>\n",
        left + cw * (j + 0.5), top + ch * ys.size() + 15, sim::HtmlEscape(xs[j]));
  }
  for (size_t i = 0; i < ys.size(); ++i) {
    o += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"tick\" text-anchor=\"end\">{}</text>\n", left - 6,
        top + ch * (i + 0.5) + 4, sim::HtmlEscape(ys[i]));
  }
  o += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"label\" text-anchor=\"middle\">{}</text>\n",
      left + cw * xs.size() / 2, top + ch * ys.size() + 35,
      sim::HtmlEscape(l.x_key.empty() ? "" : l.x_key));
  o += fmt::format(
      "<text transform=\"translate(16,{:.1f}) rotate(-90)\" class=\"label\" "
      "text-anchor=\"middle\">{}</text>\n",
      top + ch * ys.size() / 2, sim::HtmlEscape(l.y_key));
  for (const SeaState* s : p.states) {
    const size_t j = std::find(xs.begin(), xs.end(), Value(s->values, l.x_key)) - xs.begin();
    const size_t i = std::find(ys.begin(), ys.end(), Value(s->values, l.y_key)) - ys.begin();
    const double x = left + cw * j, y = top + ch * i;
    const auto it = s->stats.find(kpi);
    const bool has = it != s->stats.end() && it->second.n > 0;
    std::string fill = "#dddddd";
    if (has) {
      const double v = it->second.max;
      fill = Colour(bound && *bound > 0 ? 0.5 * v / *bound : (hi > lo ? (v - lo) / (hi - lo) : 0));
    }
    std::string tip =
        PanelTitle(l, s->values) + ", " + l.y_key + " = " + Value(s->values, l.y_key) +
        (l.x_key.empty() ? "" : ", " + l.x_key + " = " + Value(s->values, l.x_key)) +
        fmt::format(": {}, {} of {} seeds done", VerdictName(s->verdict), s->done, s->cases.size());
    o += fmt::format(
        "<g class=\"cell\" data-verdict=\"{}\"><title>{}</title>"
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
        "stroke=\"#fff\"/>\n",
        VerdictName(s->verdict), sim::HtmlEscape(tip), x, y, cw, ch, fill);
    if (has) {
      o += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"v\" text-anchor=\"middle\">{}</text>"
          "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"m\" text-anchor=\"middle\">&#956; {}</text>\n",
          x + cw / 2 - 6, y + 17, Short(it->second.max), x + cw / 2 - 6, y + 32,
          Short(it->second.mean));
    } else {
      o += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"m\" text-anchor=\"middle\">{} failed, {} not "
          "run</text>\n",
          x + cw / 2, y + 24, s->failed, s->not_run);
    }
    o += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"k\" text-anchor=\"end\">{}</text></g>\n",
        x + cw - 3, y + 15, Mark(s->verdict));
  }
  // The limit per column: a thick line over the limiting cell's top edge.
  for (size_t j = 0; j < xs.size(); ++j) {
    std::vector<const SeaState*> column;
    for (const SeaState* s : p.states)
      if (Value(s->values, l.x_key) == xs[j]) column.push_back(s);
    bool unknown = false;
    const std::optional<double> limit = LimitingValue(column, l.y_key, &unknown);
    size_t row = ys.size();  // below the grid: none operable
    if (limit) {
      for (size_t i = 0; i < ys.size(); ++i)
        if (Number(ys[i]) == *limit) row = i;
    }
    o += fmt::format(
        "<line class=\"limit\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" "
        "stroke=\"#000\" stroke-width=\"3\"{}/>\n",
        left + cw * j, top + ch * row, left + cw * (j + 1), top + ch * row,
        unknown ? " stroke-dasharray=\"6,3\"" : "");
  }
  return o + "</svg>\n";
}

std::string CriteriaText(const Criteria& c) {
  std::string t;
  const auto add = [&](const std::string& s) { t += (t.empty() ? "" : "; ") + s; };
  if (c.depth_error_peak_m)
    add(fmt::format("depth_error_peak_m &le; {:g} m", *c.depth_error_peak_m));
  if (c.velocity_error_peak_mps)
    add(fmt::format("velocity_error_peak_mps &le; {:g} m/s", *c.velocity_error_peak_mps));
  if (c.tension_max_kN) add(fmt::format("rope_tension_peak_kN &le; {:g} kN", *c.tension_max_kN));
  if (c.rope_slack) add(*c.rope_slack ? "rope slack allowed" : "no rope slack event (T &le; 0)");
  return t.empty() ? "none stated (every case that runs meets them)" : t;
}

}  // namespace

std::vector<CaseRecord> LoadRecords(const Plan& plan) {
  std::vector<CaseRecord> out;
  out.reserve(plan.cases.size());
  for (const PlanCase& c : plan.cases) {
    const std::string dir = CaseDir(plan.dir, c.id);
    const CaseStatus st = ReadCaseStatus(dir);
    CaseRecord r;
    r.state = st.state;
    r.error = st.error;
    r.kpis = ReadCaseKpis(dir);
    if (r.state == CaseState::kDone) r.missed = MissedCriteria(plan.criteria, r.kpis);
    out.push_back(std::move(r));
  }
  return out;
}

Layout ChooseLayout(const std::vector<std::string>& vary) {
  std::vector<std::string> keys;
  for (const std::string& k : vary)
    if (k != kSeedKey) keys.push_back(k);
  Layout l;
  const auto take = [&](std::initializer_list<const char*> preferred) -> std::string {
    for (const char* p : preferred) {
      const auto it = std::find(keys.begin(), keys.end(), p);
      if (it != keys.end()) {
        keys.erase(it);
        return p;
      }
    }
    if (keys.empty()) return "";
    std::string k = keys.front();
    keys.erase(keys.begin());
    return k;
  };
  l.y_key = take({"sea.hs_m", "sea.height_m"});
  l.x_key = take({"sea.tp_s", "sea.period_s"});
  l.panel_keys = keys;
  return l;
}

std::string WriteSweepCsv(const Plan& plan) {
  const std::vector<CaseRecord> records = LoadRecords(plan);
  std::string o = "id";
  for (const std::string& k : plan.vary) o += fmt::format(",{}", CsvCell(k));
  for (const std::string& k : KpiKeys()) o += "," + k;
  o += ",meets_criteria,status,wall_s,error\n";
  for (size_t i = 0; i < plan.cases.size(); ++i) {
    const PlanCase& c = plan.cases[i];
    const CaseRecord& r = records[i];
    const CaseStatus st = ReadCaseStatus(CaseDir(plan.dir, c.id));
    o += c.id;
    for (const std::string& k : plan.vary) o += fmt::format(",{}", CsvCell(c.Text(k)));
    for (const std::string& k : KpiKeys()) o += fmt::format(",{}", Cell(r.kpis.Get(k)));
    const std::string meets = r.state == CaseState::kDone ? (r.meets() ? "yes" : "no") : "";
    std::string error = r.error;
    if (r.state == CaseState::kDone && !r.missed.empty()) {
      for (const std::string& m : r.missed) error += (error.empty() ? "" : "; ") + m;
    }
    o += fmt::format(",{},{},{},{}\n", meets, StateName(r.state),
                     st.state == CaseState::kMissing ? "" : Cell(st.wall_s), CsvCell(error));
  }
  const std::string path = plan.dir + "/sweep.csv";
  sim::WriteFileAtomic(path, o);
  return path;
}

// Long on purpose, as sim::WriteReport: it gathers everything first, then writes the page top to
// bottom (summary, limits, heat maps, sea states, failed cases).
std::string WriteOperabilityReport(const Plan& plan, const std::string& kpi) {
  if (std::find(KpiKeys().begin(), KpiKeys().end(), kpi) == KpiKeys().end()) {
    std::string known;
    for (const std::string& k : KpiKeys()) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument(fmt::format("--kpi {}: not one of: {}", kpi, known));
  }
  const std::vector<CaseRecord> records = LoadRecords(plan);
  const std::vector<SeaState> states = GroupSeaStates(plan, records);
  const Layout layout = ChooseLayout(plan.vary);
  const std::vector<Panel> panels = Panels(layout, states);
  size_t n[4] = {0, 0, 0, 0};  // by CaseState
  for (const CaseRecord& r : records) ++n[static_cast<int>(r.state)];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SeaState& s : states) {
    const auto it = s.stats.find(kpi);
    if (it == s.stats.end()) continue;
    lo = std::min(lo, it->second.max), hi = std::max(hi, it->second.max);
  }
  std::optional<double> bound = Bound(plan.criteria, kpi);
  if (kpi == "rope_slack_events" && plan.criteria.rope_slack && !*plan.criteria.rope_slack)
    bound = 0.5;  // one event is over the line

  std::string h = sim::HtmlPageHead("AHC-HILS operability: " + plan.spec);
  h += "<style>body{max-width:1200px}</style>\n";  // heat maps side by side
  h += "<h1>AHC-HILS operability sweep</h1>\n";
  h += fmt::format(
      "<p>Spec <code>{}</code>, base scenario <code>{}</code>, controller <b>{}</b>, {:g} s per "
      "case. <span id=\"counts\">{} cases: {} done, {} failed, {} running, {} not "
      "run.</span></p>\n",
      sim::HtmlEscape(plan.spec), sim::HtmlEscape(plan.base), sim::HtmlEscape(plan.controller),
      plan.duration_s, records.size(), n[static_cast<int>(CaseState::kDone)],
      n[static_cast<int>(CaseState::kFailed)], n[static_cast<int>(CaseState::kRunning)],
      n[static_cast<int>(CaseState::kMissing)]);
  h += fmt::format(
      "<p>Criteria (evaluation window of each case): {}. A sea state (every varied value but the "
      "seed) is <b>operable</b> when every seed ran and meets every criterion, <b>not "
      "operable</b> when a seed that ran misses one, and <b>unknown</b> while a seed failed or "
      "has not run.</p>\n",
      CriteriaText(plan.criteria));

  // The limiting Hs per Tp and panel (heading).
  const std::vector<std::string> xs = Distinct(states, layout.x_key);
  h += fmt::format(
      "<h2>Limiting {}</h2>\n<p>The highest {} of the grid such that it and every lower one are "
      "operable; \"none\": the lowest is not; \"?\": an unknown sea state stops the walk.</p>\n"
      "<table id=\"limits\">\n<tr><th>{}</th>",
      sim::HtmlEscape(layout.y_key), sim::HtmlEscape(layout.y_key),
      layout.x_key.empty() ? "" : sim::HtmlEscape(layout.x_key) + " &rarr;");
  for (const std::string& x : xs) h += "<th>" + sim::HtmlEscape(x) + "</th>";
  h += "</tr>\n";
  for (const Panel& p : panels) {
    h += "<tr><td>" + sim::HtmlEscape(p.title) + "</td>";
    for (const std::string& x : xs) {
      std::vector<const SeaState*> column;
      for (const SeaState* s : p.states)
        if (Value(s->values, layout.x_key) == x) column.push_back(s);
      bool unknown = false;
      const std::optional<double> limit = LimitingValue(column, layout.y_key, &unknown);
      std::string text = limit ? fmt::format("{:g}", *limit) : std::string(unknown ? "" : "none");
      if (unknown) text += text.empty() ? "?" : " ?";
      h += "<td class=\"kpi\">" + (column.empty() ? std::string("-") : text) + "</td>";
    }
    h += "</tr>\n";
  }
  h += "</table>\n";

  // Heat maps.
  h += fmt::format(
      "<h2>{} by {} and {}</h2>\n<p>Each cell: the maximum across seeds (bold) and the mean "
      "(&#956;); "
      "{}; &#10003; operable, &#10007; not operable, ? unknown; the thick line tops each "
      "column's limiting cell (dashed: unknown above).</p>\n",
      sim::HtmlEscape(kpi), sim::HtmlEscape(layout.y_key),
      layout.x_key.empty() ? "-" : sim::HtmlEscape(layout.x_key),
      bound
          ? fmt::format("colour: green 0, yellow at the criterion ({:g}), red at twice it", *bound)
          : std::string("colour: green at the lowest, red at the highest"));
  h += "<div style=\"display:flex;flex-wrap:wrap;gap:1em\">\n";
  for (const Panel& p : panels)
    h += "<figure>\n" + HeatMap(layout, p, kpi, bound, lo, hi) + "</figure>\n";
  h += "</div>\n";

  // Sea states.
  h += "<h2>Sea states</h2>\n<table id=\"sea_states\">\n<tr>";
  for (const std::string& k : plan.vary)
    if (k != kSeedKey) h += "<th>" + sim::HtmlEscape(k) + "</th>";
  h += "<th>verdict</th><th>seeds done / meeting / all</th>";
  for (const std::string& k : KpiKeys()) h += "<th>" + k + "<br>mean / max</th>";
  h += "</tr>\n";
  for (const SeaState& s : states) {
    h += fmt::format("<tr data-verdict=\"{}\">", VerdictName(s.verdict));
    for (const auto& [k, v] : s.values) h += "<td class=\"kpi\">" + sim::HtmlEscape(v) + "</td>";
    h += fmt::format("<td>{}</td><td class=\"kpi\">{} / {} / {}</td>", VerdictName(s.verdict),
                     s.done, s.meeting, s.cases.size());
    for (const std::string& k : KpiKeys()) {
      const auto it = s.stats.find(k);
      h += it == s.stats.end() ? std::string("<td class=\"kpi\">-</td>")
                               : fmt::format("<td class=\"kpi\">{} / {}</td>",
                                             Short(it->second.mean), Short(it->second.max));
    }
    h += "</tr>\n";
  }
  h += "</table>\n";

  // Failed cases, and the done ones that miss a criterion.
  h += "<h2>Failed cases</h2>\n";
  std::string failed;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].state != CaseState::kFailed) continue;
    std::string values;
    for (const auto& [k, v] : plan.cases[i].values)
      values += (values.empty() ? "" : ", ") + k + " = " + plan.cases[i].Text(k);
    failed += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", plan.cases[i].id,
                          sim::HtmlEscape(values), sim::HtmlEscape(records[i].error));
  }
  h += failed.empty() ? "<p id=\"failed\">None.</p>\n"
                      : "<table id=\"failed\">\n<tr><th>case</th><th>values</th><th>error</th>"
                        "</tr>\n" +
                            failed + "</table>\n";
  h += "<p>Per case: <code>cases/ID/</code> (timeseries.csv, summary.json, scenario.yaml; "
       "<code>hils report cases/ID</code>), and every case in <code>sweep.csv</code>.</p>\n";
  h += "</body></html>\n";
  const std::string path = plan.dir + "/operability.html";
  sim::WriteFileAtomic(path, h);
  return path;
}

}  // namespace hils::sweep
