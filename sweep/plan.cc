#include "sweep/plan.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "config/loader/json.h"
#include "sim/results/recorder.h"

namespace hils::sweep {
namespace {

namespace fs = std::filesystem;

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

config::JsonValue ParseFile(const std::string& path) {
  std::string error;
  const auto doc = config::ParseJson(sim::ReadTextFile(path), &error);
  if (!doc) throw std::runtime_error(fmt::format("{}: {}", path, error));
  if (!doc->is_object()) throw std::runtime_error(fmt::format("{}: not a JSON object", path));
  return *doc;
}

const config::JsonValue& Member(const config::JsonValue& o, const char* key,
                                config::JsonValue::Kind kind, const std::string& path) {
  const config::JsonValue* m = o.Get(key);
  if (!m || m->kind != kind) throw std::runtime_error(fmt::format("{}: \"{}\" missing", path, key));
  return *m;
}

}  // namespace

std::string PlanJson(const SweepSpec& spec, const std::vector<SweepCase>& cases) {
  std::string o = "{\n";
  o += fmt::format("  \"spec\": {},\n", config::JsonQuote(spec.file));
  o += fmt::format("  \"base\": {},\n", config::JsonQuote(spec.base));
  o += fmt::format("  \"controller\": {},\n", config::JsonQuote(spec.controller));
  o += fmt::format("  \"duration_s\": {},\n", Num(spec.duration_s));
  std::string keys;
  for (const VaryKey& v : spec.vary) keys += (keys.empty() ? "" : ", ") + config::JsonQuote(v.key);
  o += fmt::format("  \"vary\": [{}],\n", keys);
  std::string crit;
  const Criteria& c = spec.criteria;
  const auto add = [&](const char* key, const std::string& value) {
    crit += fmt::format("{}\"{}\": {}", crit.empty() ? "" : ", ", key, value);
  };
  if (c.depth_error_peak_m) add("depth_error_peak_m", Num(*c.depth_error_peak_m));
  if (c.velocity_error_peak_mps) add("velocity_error_peak_mps", Num(*c.velocity_error_peak_mps));
  if (c.tension_max_kN) add("tension_max_kN", Num(*c.tension_max_kN));
  if (c.rope_slack) add("rope_slack", *c.rope_slack ? "true" : "false");
  o += fmt::format("  \"criteria\": {{{}}},\n", crit);
  o += "  \"cases\": [";
  for (size_t i = 0; i < cases.size(); ++i) {
    const SweepCase& k = cases[i];
    std::string values;
    for (size_t j = 0; j < spec.vary.size(); ++j) {
      values += fmt::format("{}{}: {}", j ? ", " : "", config::JsonQuote(spec.vary[j].key),
                            spec.vary[j].values[k.choice[j]].json);
    }
    o += fmt::format("{}\n    {{\"id\": \"{}\", \"index\": {}, \"values\": {{{}}}}}", i ? "," : "",
                     k.id, k.index, values);
  }
  o += "\n  ]\n}\n";
  return o;
}

double PlanCase::Number(const std::string& key) const {
  for (const auto& [k, v] : values)
    if (k == key && v.is_number()) return v.number;
  return std::numeric_limits<double>::quiet_NaN();
}

std::string PlanCase::Text(const std::string& key) const {
  for (const auto& [k, v] : values) {
    if (k != key) continue;
    if (v.is_number()) return fmt::format("{}", v.number);
    if (v.is_string()) return v.string;
    if (v.kind == config::JsonValue::Kind::kBool) return v.boolean ? "true" : "false";
    if (v.is_array()) {
      std::string s;
      for (const auto& e : v.array)
        s += (s.empty() ? "" : ", ") + (e.is_number() ? fmt::format("{}", e.number) : e.string);
      return "[" + s + "]";
    }
  }
  return "";
}

Plan ReadPlan(const std::string& dir) {
  const std::string path = dir + "/plan.json";
  if (!fs::exists(path))
    throw std::runtime_error(fmt::format("{}: missing: {} is not a sweep folder", path, dir));
  using K = config::JsonValue::Kind;
  const config::JsonValue doc = ParseFile(path);
  Plan p;
  p.dir = dir;
  p.spec = Member(doc, "spec", K::kString, path).string;
  p.base = Member(doc, "base", K::kString, path).string;
  p.controller = Member(doc, "controller", K::kString, path).string;
  p.duration_s = Member(doc, "duration_s", K::kNumber, path).number;
  for (const auto& k : Member(doc, "vary", K::kArray, path).array) p.vary.push_back(k.string);
  const config::JsonValue& c = Member(doc, "criteria", K::kObject, path);
  const auto num = [&](const char* key) -> std::optional<double> {
    const config::JsonValue* m = c.Get(key);
    return m && m->is_number() ? std::optional<double>(m->number) : std::nullopt;
  };
  p.criteria.depth_error_peak_m = num("depth_error_peak_m");
  p.criteria.velocity_error_peak_mps = num("velocity_error_peak_mps");
  p.criteria.tension_max_kN = num("tension_max_kN");
  if (const config::JsonValue* m = c.Get("rope_slack"); m && m->kind == K::kBool)
    p.criteria.rope_slack = m->boolean;
  for (const auto& e : Member(doc, "cases", K::kArray, path).array) {
    PlanCase pc;
    pc.id = Member(e, "id", K::kString, path).string;
    pc.index = static_cast<size_t>(Member(e, "index", K::kNumber, path).number);
    pc.values = Member(e, "values", K::kObject, path).object;
    p.cases.push_back(std::move(pc));
  }
  return p;
}

Sweep OpenSweep(const std::string& dir) {
  const Plan plan = ReadPlan(dir);
  Sweep s;
  s.spec = LoadSweepSpec(plan.spec);
  s.cases = ExpandGrid(s.spec);
  if (PlanJson(s.spec, s.cases) != sim::ReadTextFile(dir + "/plan.json")) {
    throw std::runtime_error(fmt::format(
        "{}/plan.json: {} (or its base) has changed since this plan was written; finish the sweep "
        "with the spec it was planned from, or start another with --out",
        dir, plan.spec));
  }
  return s;
}

std::string CaseDir(const std::string& dir, const std::string& id) { return dir + "/cases/" + id; }

std::string StateName(CaseState s) {
  switch (s) {
    case CaseState::kMissing:
      return "missing";
    case CaseState::kRunning:
      return "running";
    case CaseState::kDone:
      return "done";
    case CaseState::kFailed:
      return "failed";
  }
  return "?";
}

void WriteCaseStatus(const std::string& case_dir, const CaseStatus& st) {
  fs::create_directories(case_dir);
  sim::WriteFileAtomic(
      case_dir + "/status.json",
      fmt::format("{{\"state\": \"{}\", \"error\": {}, \"wall_s\": {}, \"host\": {}}}\n",
                  StateName(st.state), config::JsonQuote(st.error), Num(st.wall_s),
                  config::JsonQuote(st.host)));
}

CaseStatus ReadCaseStatus(const std::string& case_dir) {
  const std::string path = case_dir + "/status.json";
  CaseStatus st;
  if (!fs::exists(path)) return st;
  try {
    const config::JsonValue doc = ParseFile(path);
    const config::JsonValue* state = doc.Get("state");
    const std::string name = state && state->is_string() ? state->string : "";
    if (name == "running") {
      st.state = CaseState::kRunning;
    } else if (name == "done") {
      st.state = CaseState::kDone;
    } else if (name == "failed") {
      st.state = CaseState::kFailed;
    } else {
      throw std::runtime_error(
          fmt::format("{}: state \"{}\" is not running, done or failed", path, name));
    }
    if (const auto* e = doc.Get("error"); e && e->is_string()) st.error = e->string;
    if (const auto* w = doc.Get("wall_s"); w && w->is_number()) st.wall_s = w->number;
    if (const auto* h = doc.Get("host"); h && h->is_string()) st.host = h->string;
  } catch (const std::exception& e) {
    st.state = CaseState::kFailed;
    st.error = e.what();
  }
  return st;
}

}  // namespace hils::sweep
