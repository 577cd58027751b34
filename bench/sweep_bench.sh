#!/usr/bin/env bash
# Benchmark (not a test): the same small sweep with -j1 and -j2, and the speed-up of the local
# engine. 8 cases of case 1-4 with the reference law (one core each), 60 s of plant time.
#   bench/sweep_bench.sh [BUILD_DIR] [CONTROLLER]     (defaults: build, reference)
# Prints the wall times, the ratio and the load average; the ratio reaches the number of cores
# only on an otherwise idle machine (docs/sweep.md has a measurement).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
controller="${2:-reference}"
hils="$build/bin/hils"
[[ -x "$hils" ]] || { echo "sweep_bench: $hils not built" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat >"$work/bench.yaml" <<SPEC
base: $root/config/scenarios/case_1-4.yaml
controller: $controller
duration_s: 60
set:
  evaluation.start_s: 20
vary:
  sea.hs_m: [1.0, 2.0]
  sea.heading_deg: [0, 90]
  seed: [1, 2]
criteria:
  depth_error_peak_m: 0.10
SPEC
run() {  # jobs -> wall seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$hils" sweep "$work/bench.yaml" --out "$work/j$1" -j "$1" >/dev/null 2>"$work/j$1.log"
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}
echo "sweep_bench: 8 cases, controller $controller, 60 s each; $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
w1=$(run 1)
w2=$(run 2)
for c in "$work"/j1/cases/*/; do
  id=$(basename "$c")
  cmp -s "$c/timeseries.csv" "$work/j2/cases/$id/timeseries.csv" || { echo "sweep_bench: $id differs between -j1 and -j2" >&2; exit 1; }
done
printf 'sweep_bench: -j1 %.2f s, -j2 %.2f s, speed-up %.2fx (timeseries identical); load after: %s\n' \
  "$w1" "$w2" "$(awk -v a="$w1" -v b="$w2" 'BEGIN { print a / b }')" "$(cut -d' ' -f1-3 /proc/loadavg)"
