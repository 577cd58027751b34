#include "sweep/slurm.h"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hils::sweep {
namespace {

namespace fs = std::filesystem;

// `s` in single quotes for sh.
std::string Quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Runs a command through sh; its stdout, and its exit status in *status (-1: did not run).
std::string Capture(const std::string& command, int* status) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) {
    *status = -1;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  *status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

bool OnPath(const std::string& tool) {
  int status = 0;
  Capture("command -v " + tool + " >/dev/null 2>&1", &status);
  return status == 0;
}

}  // namespace

std::string SbatchScript(const SlurmOptions& o) {
  const std::string dir = fs::absolute(o.dir).lexically_normal().string();
  std::string s = "#!/bin/sh\n";
  s += "#SBATCH --job-name=hils-sweep\n";
  s += fmt::format("#SBATCH --array=0-{}\n", o.tasks - 1);
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  s += fmt::format("#SBATCH --output={}/slurm/task-%a.log\n", dir);
  s += fmt::format("exec {} sweep exec {} --task \"$SLURM_ARRAY_TASK_ID\" --tasks {}\n",
                   Quote(o.hils), Quote(dir), o.tasks);
  return s;
}

std::string SubmitSlurm(const SlurmOptions& o) {
  if (o.tasks < 1) throw std::invalid_argument("slurm: at least one array task");
  const fs::path slurm = fs::path(o.dir) / "slurm";
  fs::create_directories(slurm);
  const std::string script = (slurm / "sweep.sbatch").string();
  std::ofstream(script) << SbatchScript(o);
  if (!OnPath("sbatch")) {
    throw std::runtime_error(
        fmt::format("--engine slurm: sbatch is not on PATH; {} is written: submit it on the "
                    "cluster with sbatch",
                    script));
  }
  int status = 0;
  std::string out = Capture("sbatch --parsable " + Quote(script), &status);
  if (status != 0)
    throw std::runtime_error(fmt::format("sbatch {} failed (exit {})", script, status));
  // --parsable: "jobid" or "jobid;cluster".
  const std::string id = out.substr(0, out.find_first_of(";\n"));
  if (id.empty()) throw std::runtime_error("sbatch --parsable printed no job id");
  std::ofstream((slurm / "job_id").string()) << id << "\n";
  return id;
}

std::string SlurmStatus(const std::string& dir) {
  std::ifstream f(dir + "/slurm/job_id");
  std::string id;
  if (!f || !(f >> id)) return "";
  std::string s = "slurm job " + id;
  if (!OnPath("squeue")) return s + " (squeue not on PATH)\n";
  int status = 0;
  const std::string q = Capture("squeue -h -j " + Quote(id) + " -o \"%K %T\" 2>&1", &status);
  // A job that ended more than MinJobAge ago (300 s by default) is forgotten: squeue then exits
  // 1 with "slurm_load_jobs error: Invalid job id specified".
  if (status != 0 && q.find("Invalid job id") != std::string::npos)
    return s + ": no task queued or running (Slurm no longer lists the job)\n";
  if (status != 0) {
    const size_t end = q.find_last_not_of(" \n");
    return s + fmt::format(" (squeue exit {}{}{})\n", status, end == std::string::npos ? "" : ": ",
                           end == std::string::npos ? "" : q.substr(0, end + 1));
  }
  if (q.empty()) return s + ": no task queued or running\n";
  return s + ", tasks (index state):\n" + q;
}

}  // namespace hils::sweep
