#!/usr/bin/env bash
# scripts/slurm_local.sh end to end: start a private single-node Slurm, run a 4-task job array
# through it, check the outputs and an empty queue, stop it, and check no daemon is left.
# A Slurm that cannot start skips (exit 77, "SKIP: ...") on a developer's machine and fails under
# CI=true (scripts/setup.sh installs the packages; the cluster must run there).
set -euo pipefail
cd "$(dirname "$0")/../.."
script=$PWD/scripts/slurm_local.sh

for t in munged munge slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$t" >/dev/null 2>&1 || exec scripts/missing_dependency.sh "$t (Debian: slurmctld slurmd slurm-client munge)"
done

work=$(mktemp -d /tmp/hils-slurm-test.XXXXXX)
export HILS_SLURM_DIR=$work/cluster
unset SLURM_CONF
pids_before=()
cleanup() {
  "$script" stop >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() { echo "FAIL: $*"; for f in "$HILS_SLURM_DIR"/log/*.log; do [[ -f $f ]] && { echo "--- $f"; tail -15 "$f"; }; done; exit 1; }

if ! out=$("$script" start 2>"$work/start.err"); then
  cat "$work/start.err"
  if [[ ${CI:-} == true ]]; then
    fail "slurm_local.sh start failed (CI=true: the local Slurm must start here)"
  fi
  echo "SKIP: the local Slurm does not start on this machine (see above); CI=true makes this a failure"
  exit 77
fi
echo "$out"
conf_line=$(grep '^SLURM_CONF=' <<<"$out") || fail "start printed no SLURM_CONF= line"
export "${conf_line?}"
[[ -f $SLURM_CONF ]] || fail "SLURM_CONF=$SLURM_CONF does not exist"

"$script" status >"$work/status" || { cat "$work/status"; fail "status says not all daemons run"; }
grep -q 'idle' "$work/status" || { cat "$work/status"; fail "status shows no idle node"; }
for d in munge/munged.pid run/slurmctld.pid run/slurmd.pid; do pids_before+=("$(<"$HILS_SLURM_DIR/$d")"); done

# Idempotent: a second start keeps the same daemons and prints the same line.
out2=$("$script" start 2>/dev/null) || fail "second start failed"
[[ $(grep '^SLURM_CONF=' <<<"$out2") == "$conf_line" ]] || fail "second start printed another SLURM_CONF"
i=0
for d in munge/munged.pid run/slurmctld.pid run/slurmd.pid; do
  [[ $(<"$HILS_SLURM_DIR/$d") == "${pids_before[i]}" ]] || fail "second start restarted $d"
  i=$((i + 1))
done

# The job array `hils sweep --engine slurm` submits, in miniature.
mkdir "$work/job"
cd "$work/job"
jobid=$(sbatch --parsable --array=0-3 --wrap 'echo $SLURM_ARRAY_TASK_ID > out.$SLURM_ARRAY_TASK_ID') ||
  fail "sbatch refused the array"
[[ $jobid =~ ^[0-9]+$ ]] || fail "sbatch --parsable printed '$jobid'"
echo "submitted array job $jobid"
t0=$SECONDS
for k in 0 1 2 3; do
  until [[ -s out.$k ]]; do
    ((SECONDS - t0 < 120)) || { squeue; fail "out.$k not written within 120 s"; }
    sleep 0.5
  done
  [[ $(<"out.$k") == "$k" ]] || fail "out.$k holds '$(<"out.$k")', not $k"
done
echo "all four tasks wrote their index ($((SECONDS - t0)) s)"
until [[ -z $(squeue -h) ]]; do
  ((SECONDS - t0 < 150)) || { squeue; fail "the queue is not empty 30 s after the outputs"; }
  sleep 0.5
done
cd - >/dev/null

"$script" stop || fail "stop failed"
for pid in "${pids_before[@]}"; do
  [[ ! -d /proc/$pid ]] || fail "daemon pid $pid ($(cat "/proc/$pid/comm" 2>/dev/null)) still runs after stop"
done
for p in /proc/[0-9]*; do
  case "$(cat "$p/comm" 2>/dev/null)" in
    slurmstepd|slurmd|slurmctld|munged)
      for l in "$p"/fd/* "$p/cwd"; do
        [[ $(readlink "$l" 2>/dev/null) == "$HILS_SLURM_DIR"/* ]] &&
          fail "${p#/proc/} ($(cat "$p/comm")) still holds $(readlink "$l") after stop"
      done ;;
  esac
done
if "$script" status >"$work/status"; then cat "$work/status"; fail "status says running after stop"; fi
"$script" stop >/dev/null 2>&1 || fail "a second stop failed"
echo "PASS: local Slurm started, ran the 4-task array, stopped with nothing left"
