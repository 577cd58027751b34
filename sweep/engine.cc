#include "sweep/engine.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "runner/hil_runner.h"
#include "sim/results/recorder.h"
#include "sweep/sweep_report.h"

namespace hils::sweep {
namespace {

namespace fs = std::filesystem;

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

// Project files by absolute path, from the source tree this hils was built from when it has them
// (runner::ProjectPath looks in the working directory first): a case then runs the same program
// and map, and records the same paths in its timeseries.csv, whichever folder the engine or a
// Slurm task runs in, even one inside another checkout.
std::string AbsoluteProjectPath(const std::string& path) {
  const fs::path in_tree = fs::path(HILS_SOURCE_DIR) / path;
  if (fs::exists(in_tree)) return in_tree.lexically_normal().string();
  return fs::absolute(runner::ProjectPath(path)).lexically_normal().string();
}

// Why a run that returned is not a result: empty when it is one.
std::string RunFault(const runner::CaseResult& r) {
  if (r.plc_stopped())
    return "the PLC went to STOP" + (r.plc->fault.empty() ? "" : ": " + r.plc->fault);
  if (std::isfinite(r.summary.numeric_fault_t_s))
    return fmt::format("numeric fault in the plant at t = {:g} s", r.summary.numeric_fault_t_s);
  if (!std::isfinite(r.summary.depth_error_whole_m.peak()))
    return "the depth error is not finite (numeric fault)";
  return "";
}

}  // namespace

CaseStatus RunSweepCase(const SweepSpec& spec, const SweepCase& c, const std::string& dir,
                        const std::atomic<bool>* stop) {
  const std::string case_dir = CaseDir(dir, c.id);
  const auto t0 = std::chrono::steady_clock::now();
  CaseStatus st;
  st.host = HostName();
  // A rerun starts from an empty folder: nothing of a failed or interrupted run is left over.
  fs::remove_all(case_dir);
  st.state = CaseState::kRunning;
  WriteCaseStatus(case_dir, st);
  try {
    sim::ScenarioText text;
    const sim::Scenario sc = CaseScenario(spec, c, &text);
    sim::WriteFileAtomic(case_dir + "/scenario.yaml", text.resolved);
    runner::HilOptions o;
    o.controller = *runner::ControllerFromName(spec.controller);
    o.out_dir = case_dir;
    o.stop = stop;
    if (o.controller == runner::Controller::kSoftplc) {
      o.program = AbsoluteProjectPath("iec_programs/ahc_main.st");
    } else if (o.controller == runner::Controller::kS7) {
      o.sources = {AbsoluteProjectPath("iec_programs/s7")};
    }
    o.io = AbsoluteProjectPath("config/softplc/ahc_io.yaml");
    o.map = AbsoluteProjectPath("config/register_map.yaml");
    const runner::CaseResult r = runner::RunCase(sc, o);
    st.error = stop && *stop ? "interrupted" : RunFault(r);
  } catch (const std::exception& e) {
    st.error = e.what();
    if (st.error.empty()) st.error = "exception";
  }
  st.state = st.error.empty() ? CaseState::kDone : CaseState::kFailed;
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteCaseStatus(case_dir, st);
  return st;
}

std::vector<CaseStatus> ReadStatuses(const std::string& dir, const std::vector<SweepCase>& cases) {
  std::vector<CaseStatus> out;
  out.reserve(cases.size());
  for (const SweepCase& c : cases) out.push_back(ReadCaseStatus(CaseDir(dir, c.id)));
  return out;
}

StateCounts Count(const std::vector<CaseStatus>& statuses) {
  StateCounts n;
  for (const CaseStatus& s : statuses) {
    switch (s.state) {
      case CaseState::kDone:
        ++n.done;
        break;
      case CaseState::kFailed:
        ++n.failed;
        break;
      case CaseState::kRunning:
        ++n.running;
        break;
      case CaseState::kMissing:
        ++n.missing;
        break;
    }
  }
  return n;
}

void RunCases(const SweepSpec& spec, const std::vector<SweepCase>& cases,
              const std::vector<size_t>& selected, const std::string& dir, int jobs,
              const std::atomic<bool>* stop, const CaseCallback& on_case) {
  // As `hils run --all -j`: each case is its own run (a lockstep loop on an ephemeral port, or the
  // offline plant), so N at a time give the files of a serial run.
  std::mutex mu;
  std::atomic<size_t> next{0};
  size_t ended = 0;
  const auto worker = [&] {
    for (size_t i = next++; i < selected.size(); i = next++) {
      if (stop && *stop) break;
      const SweepCase& c = cases[selected[i]];
      const CaseStatus st = RunSweepCase(spec, c, dir, stop);
      std::lock_guard<std::mutex> lock(mu);
      ++ended;
      if (on_case) on_case(c, st, ended, selected.size());
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(selected.size())));
  std::vector<std::thread> pool;
  for (int k = 0; k < n; ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

std::vector<size_t> PendingCases(const std::vector<CaseStatus>& statuses, int task, int tasks) {
  std::vector<size_t> out;
  for (size_t i = 0; i < statuses.size(); ++i) {
    if (static_cast<int>(i % static_cast<size_t>(tasks)) != task) continue;
    if (statuses[i].state != CaseState::kDone) out.push_back(i);
  }
  return out;
}

std::vector<SweepCase> PreparePlan(const SweepSpec& spec, const std::string& dir, bool resume) {
  const std::string plan = dir + "/plan.json";
  if (resume) {
    if (!fs::exists(plan))
      throw std::runtime_error(fmt::format("--resume: {} is missing: nothing to resume", plan));
    const Sweep s = OpenSweep(dir);
    if (s.spec.file != spec.file) {
      throw std::runtime_error(
          fmt::format("--resume: {} was planned from {}, not {}", plan, s.spec.file, spec.file));
    }
    return s.cases;
  }
  if (fs::exists(plan)) {
    throw std::runtime_error(fmt::format(
        "{} exists: {} holds a sweep; --resume finishes it, or choose another --out", plan, dir));
  }
  std::vector<SweepCase> cases = ExpandAndCheck(spec);
  fs::create_directories(dir + "/cases");
  sim::WriteFileAtomic(plan, PlanJson(spec, cases));
  return cases;
}

StateCounts RunLocal(const SweepSpec& spec, const LocalOptions& o) {
  const std::vector<SweepCase> cases = PreparePlan(spec, o.dir, o.resume);
  const std::vector<size_t> selected = PendingCases(ReadStatuses(o.dir, cases), 0, 1);
  if (o.on_start) o.on_start(cases.size(), selected.size());
  RunCases(spec, cases, selected, o.dir, o.jobs, o.stop, o.on_case);
  WriteSweepCsv(ReadPlan(o.dir));
  return Count(ReadStatuses(o.dir, cases));
}

StateCounts ExecTask(const std::string& dir, int task, int tasks, int jobs,
                     const std::atomic<bool>* stop, const CaseCallback& on_case) {
  if (tasks < 1 || task < 0 || task >= tasks) {
    throw std::invalid_argument(
        fmt::format("--task {} --tasks {}: need 0 <= task < tasks", task, tasks));
  }
  const Sweep s = OpenSweep(dir);
  const std::vector<size_t> mine = PendingCases(ReadStatuses(dir, s.cases), task, tasks);
  RunCases(s.spec, s.cases, mine, dir, jobs, stop, on_case);
  std::vector<CaseStatus> all = ReadStatuses(dir, s.cases), own;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(tasks)) == task) own.push_back(all[i]);
  return Count(own);
}

}  // namespace hils::sweep
