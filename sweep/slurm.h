// The Slurm engine of `hils sweep` (--engine slurm), minimal: one job array over the plan, each
// array task running `hils sweep exec DIR --task $SLURM_ARRAY_TASK_ID --tasks N` (sweep/engine.h
// ExecTask), which honours the folder contract of sweep/plan.h.
//
//   DIR/slurm/sweep.sbatch   the batch script (#SBATCH --array=0-(N-1), --partition when given,
//                            output to DIR/slurm/task-%a.log)
//   DIR/slurm/job_id         the job id `sbatch --parsable` printed
#pragma once

#include <string>

namespace hils::sweep {

struct SlurmOptions {
  std::string dir;        ///< the sweep folder, with its plan.json
  std::string hils;       ///< the hils executable, absolute
  int tasks = 1;          ///< array tasks N
  std::string partition;  ///< empty: the cluster's default
};

/// The batch script for `options`.
std::string SbatchScript(const SlurmOptions& options);

/// Writes DIR/slurm/sweep.sbatch, submits it with `sbatch --parsable` and stores the job id in
/// DIR/slurm/job_id; returns the id. Throws std::runtime_error when sbatch is missing or fails.
std::string SubmitSlurm(const SlurmOptions& options);

/// For `hils sweep status` of a Slurm sweep: "" when DIR/slurm/job_id is absent; else the job id
/// and, when squeue exists, its `squeue -h -j JOBID -o "%K %T"` lines (array index, state), or
/// ": no task queued or running" when there is none (also once Slurm has forgotten the job).
std::string SlurmStatus(const std::string& dir);

}  // namespace hils::sweep
