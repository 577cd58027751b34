// hils sweep: operability sweeps (docs/sweep.md). A spec's grid of scenario values run with one
// controller, locally N cases at a time or as a Slurm job array, into a folder whose contract
// (sweep/plan.h) both engines and `status` / `report` share.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "apps/commands.h"
#include "sweep/engine.h"
#include "sweep/slurm.h"
#include "sweep/sweep_report.h"

namespace hils::apps {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};  // signal handlers can only reach statics

// First SIGINT/SIGTERM: take no new case, end the running ones (recorded as interrupted). A
// second: the default action, at once.
void OnSignal(int sig) {
  g_stop.store(true);
  static const char kMsg[] =
      "\nhils sweep: stopping: no new case; the running ones end as interrupted (again: abort)\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
  std::signal(sig, SIG_DFL);
}

struct SweepArgs {
  std::string spec, out, engine = "local", partition, kpi = "depth_error_peak_m";
  int jobs = 0;  // 0: the number of cores (local), one array task per case (slurm)
  bool resume = false;
  std::string dir;  // status, report, exec
  int task = -1, tasks = 0;
};

std::string Duration(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, t / 60 % 60)
                   : fmt::format("{}m{:02}s", t / 60, t % 60);
}

// Progress: a bar redrawn in place on a terminal, one plain line per case otherwise. Failures
// get a line of their own in both.
class Progress {
 public:
  Progress() : tty_(isatty(STDERR_FILENO)), t0_(std::chrono::steady_clock::now()) {}

  /// Ends a bar left open by a stop.
  void Finish() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
  }

  void Case(const sweep::SweepCase& c, const sweep::CaseStatus& st, size_t ended, size_t total) {
    if (st.state == sweep::CaseState::kFailed) ++failed_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double eta = elapsed / static_cast<double>(ended) * static_cast<double>(total - ended);
    if (tty_) {
      if (st.state == sweep::CaseState::kFailed)
        std::fprintf(stderr, "\r\033[K%s failed: %s\n", c.id.c_str(), st.error.c_str());
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(kWidth * ended / std::max<size_t>(1, total));
      std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu, %zu failed, elapsed %s, ETA %s",
                   std::string(fill, '#').c_str(), std::string(kWidth - fill, '.').c_str(), ended,
                   total, failed_, Duration(elapsed).c_str(), Duration(eta).c_str());
      open_ = ended < total;
      if (!open_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "hils sweep: [%zu/%zu] %s %s in %.1f s%s; elapsed %s, ETA %s\n", ended,
                   total, c.id.c_str(), sweep::StateName(st.state).c_str(), st.wall_s,
                   st.error.empty() ? "" : (": " + st.error).c_str(), Duration(elapsed).c_str(),
                   Duration(eta).c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
  size_t failed_ = 0;
  bool open_ = false;  // a bar drawn without its newline
};

void InstallSignals() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("hils") : p.string();
}

int PrintStatus(const std::string& dir) {
  const sweep::Plan plan = sweep::ReadPlan(dir);
  size_t n[4] = {0, 0, 0, 0};
  std::string failed;
  for (const sweep::PlanCase& c : plan.cases) {
    const sweep::CaseStatus st = sweep::ReadCaseStatus(sweep::CaseDir(dir, c.id));
    ++n[static_cast<int>(st.state)];
    if (st.state != sweep::CaseState::kFailed) continue;
    std::string values;
    for (const auto& [k, v] : c.values)
      values += (values.empty() ? "" : ", ") + k + " " + c.Text(k);
    failed += fmt::format("  {} ({}): {}\n", c.id, values, st.error);
  }
  using S = sweep::CaseState;
  std::printf("%s: %zu cases: %zu done, %zu failed, %zu running, %zu missing\n", dir.c_str(),
              plan.cases.size(), n[static_cast<int>(S::kDone)], n[static_cast<int>(S::kFailed)],
              n[static_cast<int>(S::kRunning)], n[static_cast<int>(S::kMissing)]);
  if (!failed.empty()) std::printf("failed:\n%s", failed.c_str());
  const std::string slurm = sweep::SlurmStatus(dir);
  if (!slurm.empty()) std::printf("%s", slurm.c_str());
  if (n[static_cast<int>(S::kRunning)] > 0 &&
      slurm.find(": no task queued or running") != std::string::npos)
    std::printf(
        "  no task of the job is left: a case still running was killed with its task "
        "(unless it ended just now); --resume reruns it\n");
  return 0;
}

int Report(const std::string& dir, const std::string& kpi) {
  const sweep::Plan plan = sweep::ReadPlan(dir);
  const std::string csv = sweep::WriteSweepCsv(plan);
  const std::string html = sweep::WriteOperabilityReport(plan, kpi);
  std::printf("%s\n%s\n", csv.c_str(), html.c_str());
  return 0;
}

int RunSweep(const SweepArgs& a) {
  const sweep::SweepSpec spec = sweep::LoadSweepSpec(a.spec);
  if (a.engine == "slurm") {
    const std::vector<sweep::SweepCase> cases = sweep::PreparePlan(spec, a.out, a.resume);
    sweep::SlurmOptions o;
    o.dir = a.out;
    o.hils = SelfPath();
    o.tasks = a.jobs > 0 ? std::min<int>(a.jobs, static_cast<int>(cases.size()))
                         : static_cast<int>(cases.size());
    o.partition = a.partition;
    std::string id;
    try {
      id = sweep::SubmitSlurm(o);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format(
          "{}\n  the plan is written: `hils sweep {} --out {} --engine slurm --resume` submits it "
          "again",
          e.what(), a.spec, a.out));
    }
    std::printf("hils sweep: %zu cases in %d array tasks: slurm job %s\n  hils sweep status %s\n",
                cases.size(), o.tasks, id.c_str(), a.out.c_str());
    return 0;
  }
  InstallSignals();
  Progress progress;
  sweep::LocalOptions o;
  o.dir = a.out;
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.stop = &g_stop;
  o.on_start = [&](size_t total, size_t selected) {
    std::fprintf(stderr, "hils sweep: %zu cases, %zu to run, %d at a time, into %s\n", total,
                 selected, a.jobs, a.out.c_str());
  };
  o.on_case = [&](const sweep::SweepCase& c, const sweep::CaseStatus& st, size_t ended,
                  size_t total) { progress.Case(c, st, ended, total); };
  const sweep::StateCounts n = sweep::RunLocal(spec, o);
  progress.Finish();
  const std::string html = sweep::WriteOperabilityReport(sweep::ReadPlan(a.out), a.kpi);
  std::printf("hils sweep: %zu done, %zu failed, %zu not run\n  %s/sweep.csv\n  %s\n", n.done,
              n.failed, n.missing + n.running, a.out.c_str(), html.c_str());
  if (g_stop) {
    std::printf("  interrupted: hils sweep %s --out %s --resume finishes it\n", a.spec.c_str(),
                a.out.c_str());
    return 130;
  }
  return n.failed ? 1 : 0;
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Operability sweep: a spec's grid of scenario values, locally or on Slurm (docs/sweep.md)");
  cmd->add_option("spec", a->spec, "sweep spec YAML")->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "sweep folder (plan.json, cases/ID/, sweep.csv, report)");
  cmd->add_option("-j,--jobs", a->jobs,
                  "local: cases at a time (default: the number of cores; each case is one run "
                  "on at most one core); slurm: array tasks (default: one per case)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--engine", a->engine, "local | slurm")->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("--partition", a->partition, "slurm: the partition");
  cmd->add_flag("--resume", a->resume, "rerun only the missing and failed cases of DIR's plan");
  cmd->add_option("--kpi", a->kpi, "the heat maps' KPI (default depth_error_peak_m)")
      ->check(CLI::IsMember(sweep::KpiKeys()));
  cmd->require_subcommand(0, 1);

  auto* status = cmd->add_subcommand("status", "counts done/failed/running/missing; the failures");
  status->add_option("dir", a->dir, "sweep folder")->required();
  status->callback([a] { ExitCode() = PrintStatus(a->dir); });

  auto* report = cmd->add_subcommand("report", "writes DIR/sweep.csv and DIR/operability.html");
  report->add_option("dir", a->dir, "sweep folder")->required();
  report
      ->add_option("--kpi", a->kpi,
                   "the heat maps' KPI: depth_error_peak_m (default), depth_error_rms_m, "
                   "velocity_error_peak_mps, rope_tension_peak_kN, rope_slack_events")
      ->check(CLI::IsMember(sweep::KpiKeys()));
  report->callback([a] { ExitCode() = Report(a->dir, a->kpi); });

  auto* exec = cmd->add_subcommand(
      "exec",
      "internal (one Slurm array task): runs the cases with index % N == K not done; exit 0 "
      "even when cases fail");
  exec->add_option("dir", a->dir, "sweep folder")->required();
  exec->add_option("--task", a->task, "K, this task")->required()->check(CLI::NonNegativeNumber);
  exec->add_option("--tasks", a->tasks, "N, the tasks")->required()->check(CLI::PositiveNumber);
  exec->add_option("-j,--jobs", a->jobs, "cases at a time in this task (default 1)")
      ->check(CLI::Range(1, 256));
  exec->callback([a] {
    if (a->task >= a->tasks) throw CLI::ValidationError("--task", "must be below --tasks");
    InstallSignals();
    const sweep::StateCounts n = sweep::ExecTask(
        a->dir, a->task, a->tasks, std::max(1, a->jobs), &g_stop,
        [](const sweep::SweepCase& c, const sweep::CaseStatus& st, size_t, size_t) {
          std::printf("%s %s %.1f s%s\n", c.id.c_str(), sweep::StateName(st.state).c_str(),
                      st.wall_s, st.error.empty() ? "" : (": " + st.error).c_str());
          std::fflush(stdout);
        });
    std::printf("task %d/%d: %zu done, %zu failed, %zu not run\n", a->task, a->tasks, n.done,
                n.failed, n.missing + n.running);
    ExitCode() = g_stop ? 130 : 0;
  });

  cmd->callback([a, cmd] {
    if (!cmd->get_subcommands().empty()) return;
    if (a->spec.empty()) throw CLI::RequiredError("SPEC (or a subcommand: status, report, exec)");
    if (a->out.empty()) throw CLI::RequiredError("--out");
    if (!a->partition.empty() && a->engine != "slurm")
      throw CLI::ValidationError("--partition", "needs --engine slurm");
    if (a->engine == "local" && a->jobs <= 0)
      a->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    ExitCode() = RunSweep(*a);
  });
}

}  // namespace hils::apps
