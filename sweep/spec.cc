#include "sweep/spec.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "config/loader/config_node.h"
#include "config/loader/json.h"
#include "runner/hil_runner.h"

namespace hils::sweep {
namespace {

namespace fs = std::filesystem;

// A YAML value as JSON: numbers as written when JSON spells them so (else as parsed), true and
// false, strings quoted, lists as arrays.
std::string JsonOf(const YAML::Node& n) {
  if (n.IsSequence()) {
    std::string s = "[";
    for (size_t i = 0; i < n.size(); ++i) {
      if (i) s += ',';
      s += JsonOf(n[i]);
    }
    return s + "]";
  }
  if (!n.IsScalar()) return "null";
  const std::string& t = n.Scalar();
  static const std::regex kJsonNumber(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  if (std::regex_match(t, kJsonNumber)) return t;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (!t.empty() && *end == '\0' && std::isfinite(v)) return fmt::format("{}", v);
  if (t == "true" || t == "false") return t;
  return config::JsonQuote(t);
}

std::string TextOf(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

SpecValue ValueOf(const YAML::Node& n) { return {n, TextOf(n), JsonOf(n), n.Mark().line + 1}; }

[[noreturn]] void Fail(const std::string& file, int line, const std::string& key,
                       const std::string& message) {
  throw config::ConfigError(fmt::format("{}:{}: {}: {}", file, line, key, message));
}

// A scenario key the spec may set: dotted names of mapping keys, not the sweep's own.
void CheckScenarioKey(const std::string& file, int line, const std::string& section,
                      const std::string& key) {
  static const std::regex kDotted(R"([A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*)");
  const std::string where = section + "." + key;
  if (!std::regex_match(key, kDotted))
    Fail(file, line, where, "expected a scenario key, dotted: e.g. sea.hs_m");
  if (key == "name") Fail(file, line, where, "the sweep names each case (<spec>_<id>)");
  if (key == "base") Fail(file, line, where, "the spec's own base: names the scenario");
}

// The base scenario: relative to the spec's folder, else the working directory, else the
// source tree (runner::ProjectPath), as written in the issue's examples.
std::string ResolveBase(const config::Node& root) {
  const std::string written = root.String("base");
  const fs::path p = written;
  std::vector<fs::path> tried;
  if (p.is_absolute()) {
    tried.push_back(p);
  } else {
    tried.push_back(fs::path(root.file()).parent_path() / p);
    tried.push_back(fs::current_path() / p);
    tried.push_back(fs::path(runner::ProjectPath(written)));
  }
  std::string names;
  for (const fs::path& t : tried) {
    std::error_code ec;
    const fs::path a = fs::absolute(t).lexically_normal();
    if (fs::is_regular_file(a, ec)) return fs::weakly_canonical(a).string();
    if (names.find(a.string()) == std::string::npos)
      names += (names.empty() ? "" : ", ") + a.string();
  }
  root.Fail("base", fmt::format("cannot open scenario \"{}\" (tried {})", written, names));
}

}  // namespace

const std::vector<std::string>& CriterionKeys() {
  static const std::vector<std::string> kKeys = {"depth_error_peak_m", "velocity_error_peak_mps",
                                                 "tension_max_kN", "rope_slack"};
  return kKeys;
}

SweepSpec LoadSweepSpec(const std::string& path) {
  const config::Node root = config::Node::LoadFileAsIs(path);
  SweepSpec s;
  s.file = fs::weakly_canonical(fs::absolute(path)).string();
  s.written = path;
  s.base = ResolveBase(root);
  s.controller = root.Choice("controller", {"softplc", "reference", "none", "s7"});
  s.duration_s = root.Number("duration_s", 1e-3, 1e6);
  s.duration_line = root.yaml()["duration_s"].Mark().line + 1;

  if (const auto set = root.OptionalChild("set")) {
    for (const auto& kv : set->yaml()) {
      const std::string key = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      CheckScenarioKey(set->file(), line, "set", key);
      if (kv.second.IsMap() || kv.second.IsNull())
        Fail(set->file(), line, "set." + key, "expected a value (dotted keys, not a mapping)");
      s.set.emplace_back(key, ValueOf(kv.second));
    }
  }

  const config::Node vary = root.Child("vary");
  for (const auto& kv : vary.yaml()) {
    VaryKey v;
    v.key = kv.first.Scalar();
    v.line = kv.first.Mark().line + 1;
    const std::string where = "vary." + v.key;
    CheckScenarioKey(vary.file(), v.line, "vary", v.key);
    if (!kv.second.IsSequence())
      Fail(vary.file(), v.line, where, "expected a list of values, e.g. [0.5, 1.0]");
    if (kv.second.size() == 0)
      Fail(vary.file(), v.line, where, "empty list: give at least one value");
    std::set<std::string> seen;
    for (const YAML::Node& e : kv.second) {
      SpecValue value = ValueOf(e);
      if (e.IsMap() || e.IsNull()) Fail(vary.file(), value.line, where, "expected a value");
      if (!seen.insert(value.json).second)
        Fail(vary.file(), value.line, where, fmt::format("{} is listed twice", value.text));
      v.values.push_back(std::move(value));
    }
    s.vary.push_back(std::move(v));
  }
  if (s.vary.empty()) vary.Fail("an empty grid: vary at least one key (e.g. seed: [1])");

  const config::Node c = root.Child("criteria");
  Criteria& k = s.criteria;
  if (c.Has("depth_error_peak_m")) k.depth_error_peak_m = c.Number("depth_error_peak_m", 0, 1e3);
  if (c.Has("velocity_error_peak_mps"))
    k.velocity_error_peak_mps = c.Number("velocity_error_peak_mps", 0, 1e3);
  if (c.Has("tension_max_kN")) k.tension_max_kN = c.Number("tension_max_kN", 0, 1e6);
  if (c.Has("rope_slack")) k.rope_slack = c.Bool("rope_slack");
  std::string known;
  for (const std::string& key : CriterionKeys()) known += (known.empty() ? "" : ", ") + key;
  c.Finish("the criteria are " + known);
  root.Finish();
  return s;
}

std::string CaseId(size_t index, size_t count) {
  const size_t width = std::max<size_t>(4, fmt::format("{}", count > 0 ? count - 1 : 0).size());
  return fmt::format("{:0{}}", index, width);
}

std::vector<SweepCase> ExpandGrid(const SweepSpec& spec) {
  size_t count = 1;
  for (const VaryKey& v : spec.vary) count *= v.values.size();
  std::vector<SweepCase> out(count);
  for (size_t i = 0; i < count; ++i) {
    SweepCase& c = out[i];
    c.index = i;
    c.id = CaseId(i, count);
    c.choice.resize(spec.vary.size());
    size_t rest = i;
    for (size_t k = spec.vary.size(); k-- > 0;) {
      c.choice[k] = rest % spec.vary[k].values.size();
      rest /= spec.vary[k].values.size();
    }
  }
  return out;
}

sim::Scenario CaseScenario(const SweepSpec& spec, const SweepCase& c, sim::ScenarioText* text) {
  const std::string& f = spec.written.empty() ? spec.file : spec.written;
  // Each value parsed afresh from its text: cases load in parallel, and yaml-cpp nodes shared
  // between threads are not safe to read.
  const auto fresh = [](const SpecValue& v) { return YAML::Load(v.text); };
  std::vector<config::Override> o;
  o.push_back({"name", YAML::Node(fs::path(spec.file).stem().string() + "_" + c.id), f, 1});
  o.push_back(
      {"duration_s", YAML::Node(fmt::format("{}", spec.duration_s)), f, spec.duration_line});
  for (const auto& [key, v] : spec.set) o.push_back({key, fresh(v), f, v.line});
  for (size_t k = 0; k < spec.vary.size(); ++k) {
    const SpecValue& v = spec.vary[k].values[c.choice[k]];
    o.push_back({spec.vary[k].key, fresh(v), f, v.line});
  }
  const config::Node root = config::Node::LoadFileWithOverrides(spec.base, o, f);
  // The case's scenario file: its resolved copy beside its results (RunSweepCase writes it), so
  // a case's metadata names the same file wherever the sweep folder is.
  return sim::LoadScenario(root, "scenario.yaml", text);
}

std::vector<SweepCase> ExpandAndCheck(const SweepSpec& spec) {
  std::vector<SweepCase> grid = ExpandGrid(spec);
  // Every value of every key, the others at their first value: each value is loaded once (the
  // grid's product can be large); a combination the loader refuses fails its case at run time.
  SweepCase probe = grid.front();
  CaseScenario(spec, probe);
  for (size_t k = 0; k < spec.vary.size(); ++k) {
    for (size_t j = 1; j < spec.vary[k].values.size(); ++j) {
      SweepCase c = probe;
      c.choice[k] = j;
      CaseScenario(spec, c);
    }
  }
  return grid;
}

}  // namespace hils::sweep
