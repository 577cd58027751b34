#!/usr/bin/env bash
# `hils sweep --engine slurm` against a real Slurm (issue 15): start a private single-node Slurm
# (scripts/slurm_local.sh), run a 12-case soft-PLC sweep as a job array, poll `hils sweep status`
# until every case is done and the queue is empty, run the same spec with the local engine, and
# compare every case byte for byte: timeseries.csv, scenario.yaml, plc_state.json, and summary.json
# but for the fields that legitimately differ between two runs (wall_time_s, metadata.listen: the
# gateway's loopback port; and real_time_factor, which an offline run has). Also sweep.csv of both
# folders but for wall_s. No timing is asserted; the walls are printed (docs/sweep.md, On Slurm).
# A Slurm that cannot start skips (exit 77, "SKIP: ...") on a developer's machine and fails under
# CI=true. Usage: sweep_slurm_test.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
src=$PWD
script=$src/scripts/slurm_local.sh
hils=$(cd "${1:?usage: $0 BUILD_DIR}" && pwd)/bin/hils
[[ -x $hils ]] || { echo "FAIL: no $hils"; exit 1; }

for t in munged munge slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$t" >/dev/null 2>&1 || exec scripts/missing_dependency.sh "$t (Debian: slurmctld slurmd slurm-client munge)"
done

work=$(mktemp -d /tmp/hils-sweep-slurm-test.XXXXXX)
export HILS_SLURM_DIR=$work/cluster
unset SLURM_CONF
cleanup() {
  "$script" stop >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "FAIL: $*"
  for f in "$work"/slurm/slurm/task-*.log "$HILS_SLURM_DIR"/log/*.log; do
    [[ -f $f ]] && { echo "--- $f"; tail -15 "$f"; }
  done
  exit 1
}

if ! out=$("$script" start 2>"$work/start.err"); then
  cat "$work/start.err"
  if [[ ${CI:-} == true ]]; then
    fail "slurm_local.sh start failed (CI=true: the local Slurm must start here)"
  fi
  echo "SKIP: the local Slurm does not start on this machine (see above); CI=true makes this a failure"
  exit 77
fi
conf_line=$(grep '^SLURM_CONF=' <<<"$out") || fail "start printed no SLURM_CONF= line"
export "${conf_line?}"
echo "local Slurm up: $SLURM_CONF"

# 12 cases: 3 wave heights x 4 seeds of case 1-4 with the soft-PLC, 20 plant seconds each.
n=12
cat >"$work/sweep_slurm.yaml" <<EOF
base: $src/config/scenarios/case_1-4.yaml
controller: softplc
duration_s: 20
set:
  evaluation.start_s: 5
vary:
  sea.hs_m: [1.0, 2.0, 3.0]
  seed: [1, 2, 3, 4]
criteria:
  depth_error_peak_m: 0.10
EOF

# The Slurm engine from another working directory, one that looks like a checkout (its own
# iec_programs/ and config/), with relative paths; the local engine below runs from the source
# tree. A case must run the same files and record the same paths either way.
mkdir -p "$work/tree/iec_programs" "$work/tree/config/softplc"
cp iec_programs/ahc_main.st "$work/tree/iec_programs/"
cp config/register_map.yaml "$work/tree/config/"
cp config/softplc/ahc_io.yaml "$work/tree/config/softplc/"
t_submit=$(date +%s.%N)
(cd "$work/tree" && "$hils" sweep ../sweep_slurm.yaml --out ../slurm --engine slurm) >"$work/submit.out" 2>&1 ||
  { cat "$work/submit.out"; fail "hils sweep --engine slurm failed"; }
cat "$work/submit.out"
grep -Eq "^hils sweep: $n cases in $n array tasks: slurm job [0-9]+" "$work/submit.out" ||
  fail "unexpected submit output"
jobid=$(<"$work/slurm/slurm/job_id")
grep -q -- "--array=0-$((n - 1))" "$work/slurm/slurm/sweep.sbatch" || fail "sweep.sbatch has no --array=0-$((n - 1))"

# Poll until every case is done and Slurm has no task of the job left (generous: a loaded 2-core
# machine runs two tasks at a time).
t0=$SECONDS
while :; do
  st=$("$hils" sweep status "$work/slurm") || fail "hils sweep status failed: $st"
  nfailed=$(grep -Eo '[0-9]+ failed,' <<<"$st" | head -1)
  [[ $nfailed == "0 failed," ]] || { echo "$st"; fail "a case failed under Slurm"; }
  if grep -q ": $n cases: $n done, 0 failed, 0 running, 0 missing" <<<"$st" &&
     grep -q "^slurm job $jobid: no task queued or running" <<<"$st"; then
    break
  fi
  if ((SECONDS - t0 > 900)); then
    echo "$st"; squeue || true; fail "the Slurm sweep did not finish within 900 s"
  fi
  sleep 1
done
t_done=$(date +%s.%N)
echo "$st"
# Each task ran its own case and logged it.
for ((k = 0; k < n; k++)); do
  log=$work/slurm/slurm/task-$k.log
  [[ -f $log ]] || fail "no $log"
  grep -q "^task $k/$n: 1 done, 0 failed, 0 not run" "$log" || { cat "$log"; fail "task $k's log"; }
done

t_local0=$(date +%s.%N)
"$hils" sweep "$work/sweep_slurm.yaml" --out "$work/local" -j2 >"$work/local.out" 2>&1 ||
  { cat "$work/local.out"; fail "the local engine failed"; }
t_local1=$(date +%s.%N)
"$hils" sweep report "$work/slurm" >/dev/null || fail "hils sweep report of the Slurm folder failed"

# Byte for byte, case by case.
[[ $(ls "$work/slurm/cases" | wc -l) == "$n" ]] || fail "not $n case folders under Slurm"
cmp "$work/slurm/plan.json" "$work/local/plan.json" >/dev/null || fail "the plans differ"
# The summary.json fields two runs of one case may differ in (one key per line).
volatile='^ *"(wall_time_s|real_time_factor|listen)": '
for d in "$work"/local/cases/*/; do
  id=$(basename "$d")
  s=$work/slurm/cases/$id
  for f in timeseries.csv scenario.yaml plc_state.json; do
    [[ -s $d/$f ]] || fail "$id: no local $f"
    cmp "$d/$f" "$s/$f" || fail "$id: $f differs between the engines"
  done
  diff <(grep -Ev "$volatile" "$d/summary.json") <(grep -Ev "$volatile" "$s/summary.json") ||
    fail "$id: summary.json KPIs differ between the engines"
  grep -Eq '"depth_error_peak_m": [0-9]' "$s/summary.json" || fail "$id: no depth_error_peak_m"
  grep -Eq '^ *"wall_time_s": ' "$s/summary.json" && grep -Eq '^ *"listen": ' "$s/summary.json" ||
    fail "$id: summary.json has no wall_time_s or metadata.listen: is this the layout compared?"
done
# sweep.csv but its wall_s column.
col=$(head -1 "$work/local/sweep.csv" | tr ',' '\n' | grep -nx wall_s | cut -d: -f1)
[[ -n $col ]] || fail "sweep.csv has no wall_s column"
cmp <(cut -d, -f"$col" --complement "$work/local/sweep.csv") \
    <(cut -d, -f"$col" --complement "$work/slurm/sweep.csv") || fail "sweep.csv differs but for wall_s"

awk -v a="$t_submit" -v b="$t_done" -v c="$t_local0" -v d="$t_local1" -v n="$n" 'BEGIN {
  printf "walls (no bound): slurm %.1f s from sbatch to the last case done (polled each 1 s), local -j2 %.1f s; %d cases\n", b - a, d - c, n }'
uptime
"$script" stop >/dev/null || fail "slurm_local.sh stop failed"
echo "PASS: $n cases under Slurm (job $jobid) and locally: timeseries.csv, scenario.yaml, plc_state.json and the summary.json KPIs byte-identical"
