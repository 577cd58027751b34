#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, HILS_FUZZ=ON in build-san/ with clang, ASan and UBSan) and
# runs each for S seconds on its seed corpus, two at a time. Per target it prints one line:
#   fuzz: TARGET: N execs in S s (R/s), cov C, ft F, corpus K inputs, findings 0|1
# and, for a finding, the saved input (build-san/fuzz/artifacts/TARGET/) and the reproducer.
# Exit 1 if any target found something. Usage:
#   scripts/fuzz.sh [--seconds S] [--jobs J] [--no-build] [TARGET...]
# TARGET is a name from fuzz/*_fuzz.cc without _fuzz.cc (default: all). The committed corpus
# (fuzz/corpus/TARGET) is only read; new inputs go to build-san/fuzz/corpus/TARGET, which later
# runs continue from. docs/reliability.md, "Fuzzing", says what each target checks.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=60
jobs=2
build=1
targets=()
while (($#)); do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if ((${#targets[@]} == 0)); then
  for f in fuzz/*_fuzz.cc; do t=$(basename "$f" _fuzz.cc); targets+=("$t"); done
fi
B=build-san
if ((build)); then
  bash scripts/sanitize_build.sh fuzz || exit 1
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
lsan_supp=$PWD/fuzz/lsan.supp
[[ -f $lsan_supp ]] && export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$lsan_supp}

run_one() {
  local t=$1 bin=$B/fuzz/${1}_fuzz
  local work=$B/fuzz/corpus/$t art=$B/fuzz/artifacts/$t/ log=$B/fuzz/$t.log
  mkdir -p "$work" "$art"
  local dict=()
  [[ -f fuzz/$t.dict ]] && dict=(-dict=fuzz/$t.dict)
  [[ -d fuzz/corpus/$t ]] || { echo "fuzz: $t: no seed corpus fuzz/corpus/$t" >"$log"; return 1; }
  local t0=$SECONDS rc=0
  "$bin" "$work" "fuzz/corpus/$t" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art" >"$log" 2>&1 || rc=$?
  echo $((SECONDS - t0)) >"$B/fuzz/$t.seconds"  # wall time: shorter than S after a finding
  return "$rc"
}

summary() {
  local t=$1 rc=$2 log=$B/fuzz/$1.log
  local execs time rate cov ft corpus findings=0
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  time=$(cat "$B/fuzz/$t.seconds" 2>/dev/null)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corpus=$(find "$B/fuzz/corpus/$t" -type f | wc -l)
  if ((rc != 0)); then findings=1; fi
  echo "fuzz: $t: ${execs:-?} execs in ${time:-?} s (${rate:-?}/s), cov ${cov:-?}, ft ${ft:-?}, corpus $corpus inputs, findings $findings"
  if ((findings)); then
    grep -m3 -E 'ERROR: |runtime error:|SUMMARY: ' "$log" | sed 's/^/    /'
    local a
    a=$(grep -o "Test unit written to .*" "$log" | tail -1 | sed 's/Test unit written to //')
    echo "    input: ${a:-(none written)}; log: $log"
    [[ -n $a ]] && echo "    reproduce: $B/fuzz/${t}_fuzz $a"
  fi
}

failed=0
pids=()
names=()
for t in "${targets[@]}"; do
  [[ -x $B/fuzz/${t}_fuzz ]] || { echo "fuzz: $t: no executable $B/fuzz/${t}_fuzz" >&2; failed=1; continue; }
  run_one "$t" &
  pids+=($!)
  names+=("$t")
  # At most $jobs at a time: wait for the oldest.
  if ((${#pids[@]} >= jobs)); then
    wait "${pids[0]}"; rc=$?
    summary "${names[0]}" "$rc"; ((rc)) && failed=1
    pids=("${pids[@]:1}"); names=("${names[@]:1}")
  fi
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}"; rc=$?
  summary "${names[$i]}" "$rc"; ((rc)) && failed=1
done
exit "$failed"
