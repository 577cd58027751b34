#include "sweep/operability.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "sim/results/report.h"

namespace hils::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ValueNumber(const std::vector<std::pair<std::string, std::string>>& values,
                   const std::string& key) {
  for (const auto& [k, v] : values) {
    if (k != key) continue;
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    return end != v.c_str() && *end == '\0' ? x : kNaN;
  }
  return kNaN;
}

}  // namespace

CaseKpis NoKpis() { return {kNaN, kNaN, kNaN, kNaN, kNaN}; }

const std::vector<std::string>& KpiKeys() {
  static const std::vector<std::string> kKeys = {"depth_error_peak_m", "depth_error_rms_m",
                                                 "velocity_error_peak_mps", "rope_tension_peak_kN",
                                                 "rope_slack_events"};
  return kKeys;
}

double CaseKpis::Get(const std::string& key) const {
  if (key == "depth_error_peak_m") return depth_error_peak_m;
  if (key == "depth_error_rms_m") return depth_error_rms_m;
  if (key == "velocity_error_peak_mps") return velocity_error_peak_mps;
  if (key == "rope_tension_peak_kN") return rope_tension_peak_kN;
  if (key == "rope_slack_events") return rope_slack_events;
  return kNaN;
}

CaseKpis ReadCaseKpis(const std::string& case_dir) {
  const std::string path = case_dir + "/summary.json";
  if (!std::filesystem::exists(path)) return NoKpis();
  sim::SummaryJson s;
  try {
    s = sim::ReadSummaryJson(path);
  } catch (const std::exception&) {
    return NoKpis();
  }
  const auto num = [&](const char* k) {
    const auto it = s.numbers.find(k);
    return it == s.numbers.end() ? kNaN : it->second;
  };
  return {num("depth_error_peak_m"), num("depth_error_rms_m"), num("velocity_error_peak_mps"),
          num("rope_tension_peak_kN"), num("rope_slack_events")};
}

std::vector<std::string> MissedCriteria(const Criteria& c, const CaseKpis& k) {
  std::vector<std::string> out;
  const auto bound = [&](const char* name, double value, const std::optional<double>& max,
                         const char* kpi) {
    if (!max) return;
    if (!std::isfinite(value)) {
      out.push_back(fmt::format("{}: {} not evaluated", name, kpi));
    } else if (value > *max) {
      out.push_back(fmt::format("{}: {} {:.6g} > {:g}", name, kpi, value, *max));
    }
  };
  bound("depth_error_peak_m", k.depth_error_peak_m, c.depth_error_peak_m, "depth_error_peak_m");
  bound("velocity_error_peak_mps", k.velocity_error_peak_mps, c.velocity_error_peak_mps,
        "velocity_error_peak_mps");
  bound("tension_max_kN", k.rope_tension_peak_kN, c.tension_max_kN, "rope_tension_peak_kN");
  if (c.rope_slack && !*c.rope_slack) {
    if (!std::isfinite(k.rope_slack_events)) {
      out.push_back("rope_slack: rope_slack_events not evaluated");
    } else if (k.rope_slack_events > 0) {
      out.push_back(fmt::format("rope_slack: {:g} slack events", k.rope_slack_events));
    }
  }
  return out;
}

std::vector<SeaState> GroupSeaStates(const Plan& plan, const std::vector<CaseRecord>& records) {
  std::vector<SeaState> out;
  std::map<std::vector<std::pair<std::string, std::string>>, size_t> index;
  for (size_t i = 0; i < plan.cases.size() && i < records.size(); ++i) {
    std::vector<std::pair<std::string, std::string>> values;
    for (const std::string& k : plan.vary)
      if (k != kSeedKey) values.emplace_back(k, plan.cases[i].Text(k));
    const auto [it, fresh] = index.emplace(values, out.size());
    if (fresh) out.push_back(SeaState{values, {}, 0, 0, 0, 0, Verdict::kUnknown, {}});
    SeaState& s = out[it->second];
    s.cases.push_back(i);
    const CaseRecord& r = records[i];
    if (r.state == CaseState::kDone) {
      ++s.done;
      if (r.missed.empty()) ++s.meeting;
      for (const std::string& key : KpiKeys()) {
        const double v = r.kpis.Get(key);
        if (!std::isfinite(v)) continue;
        KpiStat& st = s.stats[key];
        st.max = st.n ? std::max(st.max, v) : v;
        st.mean += (v - st.mean) / static_cast<double>(++st.n);
      }
    } else if (r.state == CaseState::kFailed) {
      ++s.failed;
    } else {
      ++s.not_run;
    }
  }
  for (SeaState& s : out) {
    if (s.meeting < s.done) {
      s.verdict = Verdict::kNotOperable;  // a seed that ran misses a criterion
    } else {
      s.verdict = s.done == s.cases.size() ? Verdict::kOperable : Verdict::kUnknown;
    }
  }
  return out;
}

std::optional<double> LimitingValue(const std::vector<const SeaState*>& states,
                                    const std::string& y_key, bool* unknown) {
  std::vector<const SeaState*> sorted = states;
  std::sort(sorted.begin(), sorted.end(), [&](const SeaState* a, const SeaState* b) {
    return ValueNumber(a->values, y_key) < ValueNumber(b->values, y_key);
  });
  *unknown = false;
  std::optional<double> limit;
  for (const SeaState* s : sorted) {
    if (s->verdict == Verdict::kUnknown) {
      *unknown = true;
      break;
    }
    if (s->verdict == Verdict::kNotOperable) break;
    limit = ValueNumber(s->values, y_key);
  }
  return limit;
}

}  // namespace hils::sweep
