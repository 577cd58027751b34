#!/usr/bin/env bash
# Soak test (issue 14, part 3): a realtime gateway and the soft-PLC in real time, under load from
# two WebSocket viewers of the web view, four abusive Modbus clients (garbage, half frames, a
# connect flood within --max-clients, refused requests), one `hils regmap watch` and a good
# polling client. First a quiet run (gateway + soft-PLC only) gives the loop-latency baseline.
#
#   bench/soak.sh [--minutes M] [--warmup-minutes W] [--quiet-minutes Q] [--rss-mb R]
#                 [--p99-factor F] [--out DIR] [--scenario F] [--build DIR]
#
#   --minutes M         the soak run (default 60)
#   --warmup-minutes W  samples before W minutes are not judged (default 5)
#   --quiet-minutes Q   the quiet baseline run (default: M, at most 3)
#   --rss-mb R          the bound on RSS growth after the warm-up, per process (default 1)
#   --p99-factor F      soak loop-latency p99 <= F x the quiet run's (default 2)
#   --p99-floor-ms D    ... or <= the quiet run's + D ms, whichever is larger (default 0)
#   --out DIR           results (default results/soak/<UTC time>)
#   --scenario F        default config/scenarios/case_1-3.yaml
#   --build DIR         where bin/hils is (default build)
#
# Samples every 10 s (RSS, open descriptors, CPU of the gateway and the soft-PLC) into
# DIR/samples.csv. Checks, each printed as a verdict line (PASS/FAIL check: figures) and in
# DIR/verdict.txt; exit 1 when one fails:
#   rss       RSS growth after the warm-up (max sample - sample at the warm-up's end) <= R MB
#   fds       descriptors flat: with the abusers paused (connections closed, 3 s to settle),
#             the count at the end equals the count at the warm-up's end; and no sample after
#             the warm-up exceeds the paused count by more than the clients' connections
#   good      the good client and the soft-PLC see zero Modbus exceptions (and no failures)
#   safe      no safe-state entry in the soak run (gateway summary safety_events = 0)
#   p99       gateway loop-latency p99 of the soak run <= max(F x quiet, quiet + D) (the
#             latency is the plant steps from a sample to the PLC's echo of it, whole ms)
#   watch     regmap watch still runs at the end
# The CI version (ctest soak_ci): --minutes 3 --warmup-minutes 1 --rss-mb 2.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

minutes=60 warmup=5 quiet_min="" rss_mb=1 p99_factor=2 p99_floor=0 out="" build=build
scenario=config/scenarios/case_1-3.yaml
while (($#)); do
  case "$1" in
    --minutes) minutes=${2:?}; shift 2 ;;
    --warmup-minutes) warmup=${2:?}; shift 2 ;;
    --quiet-minutes) quiet_min=${2:?}; shift 2 ;;
    --rss-mb) rss_mb=${2:?}; shift 2 ;;
    --p99-factor) p99_factor=${2:?}; shift 2 ;;
    --p99-floor-ms) p99_floor=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --scenario) scenario=${2:?}; shift 2 ;;
    --build) build=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,35p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
num() { [[ $2 =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: $1 must be a number, not '$2'" >&2; exit 2; }; }
num --minutes "$minutes"; num --warmup-minutes "$warmup"; num --rss-mb "$rss_mb"
num --p99-factor "$p99_factor"; num --p99-floor-ms "$p99_floor"
[[ -n $quiet_min ]] || quiet_min=$(awk -v m="$minutes" 'BEGIN { print (m < 3 ? m : 3) }')
num --quiet-minutes "$quiet_min"
awk -v w="$warmup" -v m="$minutes" 'BEGIN { exit !(w < m) }' ||
  { echo "soak: --warmup-minutes must be less than --minutes" >&2; exit 2; }

[[ $build == /* ]] || build=$repo/$build
hils=$build/bin/hils
[[ -x $hils ]] || { echo "soak: no $hils (build first: cmake --build BUILD --target hils)" >&2; exit 1; }
py=/usr/bin/python3
[[ -x $py ]] || { echo "soak: needs $py" >&2; exit 1; }
clients=$repo/bench/soak_clients.py
[[ -f $scenario ]] || { echo "soak: no scenario $scenario" >&2; exit 1; }
out=${out:-results/soak/$(date -u +%Y%m%dT%H%M%SZ)}
mkdir -p "$out"
out=$(cd "$out" && pwd)
log() { echo "soak: $*" | tee -a "$out/soak.log" >&2; }

# ---- processes: all started here, all stopped on any exit (and Ctrl-C) ----
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
  pids=()
  rm -f "$out/pause"
}
trap cleanup EXIT
trap 'log "interrupted"; exit 130' INT TERM

listening_ports() {
  local f
  for f in /proc/net/tcp /proc/net/tcp6; do
    [[ -r $f ]] || continue
    awk 'NR > 1 && $4 == "0A" {n = split($2, a, ":"); print a[n]}' "$f" |
      while read -r hex; do echo $((16#$hex)); done
  done | sort -un
}
free_port() {  # a port nobody listens on, from $1 up, not in $2
  local p=$1 taken
  taken=$(listening_ports)
  while grep -qx "$p" <<<"$taken" || [[ " $2 " == *" $p "* ]]; do p=$((p + 1)); done
  echo "$p"
}
wait_port() {  # port pid what
  local t0=$SECONDS
  until listening_ports | grep -qx "$1"; do
    kill -0 "$2" 2>/dev/null || { log "$3 exited before listening on $1"; return 1; }
    ((SECONDS - t0 < 60)) || { log "$3 not listening on $1 after 60 s"; return 1; }
    sleep 0.2
  done
}

clk_tck=$(getconf CLK_TCK)
declare -A last_ticks=()
sample() {  # phase t_s name pid  -> a samples.csv row
  local rss fds ticks stat cpu key="$3"
  [[ -r /proc/$4/status ]] || return 0
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$4/status")
  fds=$(find "/proc/$4/fd" -mindepth 1 -maxdepth 1 2>/dev/null | wc -l)
  stat=$(<"/proc/$4/stat")
  read -r -a f <<<"${stat##*) }"
  ticks=$((f[11] + f[12]))   # utime + stime (fields 14, 15)
  if [[ -n ${last_ticks[$key]:-} ]]; then
    cpu=$(awk -v d=$((ticks - ${last_ticks[$key]%:*})) -v dt="$(awk -v a="$2" -v b="${last_ticks[$key]#*:}" 'BEGIN{print a-b}')" \
      -v hz="$clk_tck" 'BEGIN { printf "%.1f", (dt > 0 ? 100 * d / hz / dt : 0) }')
  else
    cpu=""
  fi
  last_ticks[$key]=$ticks:$2
  echo "$1,$2,$3,$rss,$fds,$cpu" >>"$out/samples.csv"
}

# A phase: gateway (realtime) + soft-PLC (realtime), with the abusers when $1 = soak.
run_phase() {  # phase minutes
  local phase=$1 secs dir gw_port http_port gw sp t0 t next warm_done=0 p
  secs=$(awk -v m="$2" 'BEGIN { printf "%d", m * 60 }')
  dir=$out/$phase
  mkdir -p "$dir"
  last_ticks=()
  gw_port=$(free_port 15020 "")
  http_port=$(free_port 18080 "$gw_port")
  log "$phase: ${secs} s, gateway 127.0.0.1:$gw_port (web 127.0.0.1:$http_port), scenario $scenario"
  "$hils" gateway --scenario "$scenario" --clock realtime --listen "127.0.0.1:$gw_port" \
    --http "127.0.0.1:$http_port" --out "$dir/gateway" --quiet >"$dir/gateway.log" 2>&1 &
  gw=$!
  pids+=("$gw")
  wait_port "$gw_port" "$gw" gateway || { tail -20 "$dir/gateway.log" >&2; return 1; }
  "$hils" softplc --program iec_programs/ahc_main.st --scenario "$scenario" \
    --connect "127.0.0.1:$gw_port" --json "$dir/softplc.json" >"$dir/softplc.log" 2>&1 &
  sp=$!
  pids+=("$sp")
  local client_pids=()
  if [[ $phase == soak ]]; then
    for k in 1 2; do
      "$py" "$clients" ws "127.0.0.1:$http_port" --stats "$dir/ws$k.json" &
      client_pids+=($!)
    done
    for m in garbage half flood badreq; do
      "$py" "$clients" abuse "$m" "127.0.0.1:$gw_port" --pause-file "$out/pause" \
        --stats "$dir/abuse_$m.json" --width 6 &
      client_pids+=($!)
    done
    # its screens go nowhere (an hour of them is ~50 MB); its errors to watch.err
    "$hils" regmap watch "127.0.0.1:$gw_port" --interval-ms 500 >/dev/null 2>"$dir/watch.err" &
    client_pids+=($!)
    "$py" "$clients" good "127.0.0.1:$gw_port" --stats "$dir/good.json" &
    client_pids+=($!)
    pids+=("${client_pids[@]}")
  fi
  t0=$(date +%s.%N)
  next=0
  while :; do
    t=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN { printf "%.1f", a - b }')
    for p in "$gw" "$sp"; do
      kill -0 "$p" 2>/dev/null || { log "$phase: $( [[ $p == "$gw" ]] && echo gateway || echo soft-PLC) exited early"; tail -20 "$dir"/*.log >&2; return 1; }
    done
    sample "$phase" "$t" gateway "$gw"
    sample "$phase" "$t" softplc "$sp"
    if [[ $phase == soak ]] && ((warm_done == 0)) && awk -v t="$t" -v w="$warmup" 'BEGIN { exit !(t >= w * 60) }'; then
      warm_done=1
      paused_fds "$phase" warmup "$gw" "$sp"
    fi
    awk -v t="$t" -v s="$secs" 'BEGIN { exit !(t + 10 > s) }' && break
    next=$((next + 10))
    while awk -v a="$(date +%s.%N)" -v b="$t0" -v n="$next" 'BEGIN { exit !(a - b < n) }'; do sleep 0.5; done
  done
  sleep "$(awk -v a="$(date +%s.%N)" -v b="$t0" -v s="$secs" 'BEGIN { d = s - (a - b); print (d > 0 ? d : 0) }')"
  if [[ $phase == soak ]]; then
    paused_fds "$phase" end "$gw" "$sp"
    # regmap watch is the second-to-last client started
    kill -0 "${client_pids[-2]}" 2>/dev/null && echo yes >"$dir/watch_alive" || echo no >"$dir/watch_alive"
  fi
  # Stop: the clients, then the gateway (its summary), then the soft-PLC, which by then has lost
  # its link (exit 4 expected; the gateway is stopped first so that the soft-PLC leaving does not
  # trip the safe state it judges).
  for p in "${client_pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${client_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  kill -INT "$gw"
  local rc=0
  wait "$gw" || rc=$?
  ((rc == 0 || rc == 130)) || log "$phase: gateway exit $rc"
  kill -INT "$sp" 2>/dev/null || true
  rc=0
  wait "$sp" || rc=$?
  ((rc == 0 || rc == 4)) || { log "$phase: soft-PLC exit $rc"; tail -20 "$dir/softplc.log" >&2; return 1; }
  pids=()
  [[ -s $dir/gateway/summary.json ]] || { log "$phase: no gateway summary.json"; return 1; }
  [[ -s $dir/softplc.json ]] || { log "$phase: no softplc.json"; return 1; }
}

# Descriptors with the abusers' connections closed: pause them, 3 s to settle, count.
paused_fds() {  # phase when gw sp
  : >"$out/pause"
  sleep 3
  echo "$2,$(find "/proc/$3/fd" -mindepth 1 -maxdepth 1 | wc -l),$(find "/proc/$4/fd" -mindepth 1 -maxdepth 1 | wc -l)" \
    >>"$out/paused_fds.csv"
  rm -f "$out/pause"
}

echo "phase,t_s,process,rss_kB,fds,cpu_pct" >"$out/samples.csv"
echo "when,gateway_fds,softplc_fds" >"$out/paused_fds.csv"
{
  echo "started $(date -u +%FT%TZ) on $(hostname), $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "soak ${minutes} min (warm-up ${warmup} min), quiet baseline ${quiet_min} min, RSS bound ${rss_mb} MB, p99 factor ${p99_factor}"
} >>"$out/soak.log"
run_phase quiet "$quiet_min"
run_phase soak "$minutes"
echo "ended $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)" >>"$out/soak.log"

# ---- verdicts ----
rc=0
"$py" - "$out" "$warmup" "$rss_mb" "$p99_factor" "$p99_floor" <<'EOF' || rc=$?
import csv, json, os, sys
out, warm_min, rss_mb, factor = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
floor = float(sys.argv[5])
rows = [r for r in csv.DictReader(open(f"{out}/samples.csv")) if r["phase"] == "soak"]
paused = {r["when"]: r for r in csv.DictReader(open(f"{out}/paused_fds.csv"))}
def js(p):
    return json.load(open(p))
verdicts, figures = [], {}
def check(name, ok, text):
    verdicts.append(f"{'PASS' if ok else 'FAIL'} {name}: {text}")

warm_s = warm_min * 60
for proc in ("gateway", "softplc"):
    post = [r for r in rows if r["process"] == proc and float(r["t_s"]) >= warm_s]
    if not post:
        check(f"rss {proc}", False, "no sample after the warm-up")
        continue
    ref = int(post[0]["rss_kB"])
    peak = max(int(r["rss_kB"]) for r in post)
    grow = peak - ref
    figures[f"{proc}_rss_start_kB"] = ref
    figures[f"{proc}_rss_peak_kB"] = peak
    figures[f"{proc}_rss_end_kB"] = int(post[-1]["rss_kB"])
    check(f"rss {proc}", grow <= rss_mb * 1024,
          f"{ref} kB at {post[0]['t_s']} s -> peak {peak} kB (+{grow} kB; bound {rss_mb * 1024:.0f} kB)")
    cpus = [float(r["cpu_pct"]) for r in post if r["cpu_pct"]]
    figures[f"{proc}_cpu_mean_pct"] = round(sum(cpus) / len(cpus), 1) if cpus else None
    figures[f"{proc}_cpu_max_pct"] = max(cpus) if cpus else None
    fds = [int(r["fds"]) for r in post]
    figures[f"{proc}_fds_min"], figures[f"{proc}_fds_max"] = min(fds), max(fds)
    col = f"{proc}_fds"
    if "warmup" in paused and "end" in paused:
        a, b = int(paused["warmup"][col]), int(paused["end"][col])
        # live samples may hold the clients' open connections: at most 4 abusers (the flood's
        # 6 at once) + watch + good + 2 viewers = 15 more than paused
        slack = 15 if proc == "gateway" else 0
        check(f"fds {proc}", a == b and max(fds) <= a + slack,
              f"paused {a} at the warm-up's end, {b} at the end; live {min(fds)}..{max(fds)} (bound {a + slack})")
        figures[f"{proc}_fds_paused"] = [a, b]
    else:
        check(f"fds {proc}", False, "no paused descriptor counts")

good = js(f"{out}/soak/good.json")
sp = js(f"{out}/soak/softplc.json")
figures["good"] = good
figures["softplc_modbus_exceptions"] = sp["modbus_exceptions"]
figures["softplc_link_down_cycles"] = sp["link_down_cycles"]
figures["softplc_reconnects"] = sp["reconnects"]
check("good", good["exceptions"] == 0 and good["failures"] == 0 and good["replies"] > 0
      and sp["modbus_exceptions"] == 0 and sp["reconnects"] == 0,
      f"good client {good['replies']} replies, {good['exceptions']} exceptions, {good['failures']} failures; "
      f"soft-PLC {sp['requests']} requests, {sp['modbus_exceptions']} exceptions, {sp['reconnects']} reconnects, "
      f"{sp['link_down_cycles']} link-down cycles")

gs = js(f"{out}/soak/gateway/summary.json")
gq = js(f"{out}/quiet/gateway/summary.json")
def extra(s, k):
    return s.get("extra", s).get(k, s.get(k))
watch_alive = open(f"{out}/soak/watch_alive").read().strip()
check("watch", watch_alive == "yes", f"regmap watch running at the end: {watch_alive}"
      + (f" ({open(out + '/soak/watch.err').read().strip()[-200:]})" if watch_alive != "yes" else ""))
safety = extra(gs, "safety_events")
check("safe", safety == 0, f"{safety} safe-state entries (quiet run: {extra(gq, 'safety_events')})")
p_s, p_q = extra(gs, "loop_latency_p99_ms"), extra(gq, "loop_latency_p99_ms")
bound = max(factor * (p_q or 0), (p_q or 0) + floor)
check("p99", p_q is not None and p_s is not None and p_q > 0 and p_s <= bound,
      f"loop latency p99 {p_s} ms under load vs {p_q} ms quiet (bound max({factor} x, +{floor:g} ms) = {bound:.2f} ms); "
      f"p50 {extra(gs, 'loop_latency_p50_ms')} / {extra(gq, 'loop_latency_p50_ms')} ms, "
      f"max {extra(gs, 'loop_latency_max_ms')} / {extra(gq, 'loop_latency_max_ms')} ms")
sq = js(f"{out}/quiet/softplc.json")
for k in ("cycle_time", "wake_latency", "period"):
    figures[f"softplc_{k}_p99_us"] = [sp[k]["p99_us"], sq[k]["p99_us"]]
for k in ("loop_latency_p50_ms", "loop_latency_p99_ms", "loop_latency_max_ms", "loop_latency_samples",
          "requests", "exceptions", "connections", "refused_connections", "dropped_connections",
          "late_steps", "steps", "wall_time_s"):
    figures[f"gateway_{k}"] = [extra(gs, k), extra(gq, k)]
for name in ("ws1", "ws2", "abuse_garbage", "abuse_half", "abuse_flood", "abuse_badreq"):
    p = f"{out}/soak/{name}.json"
    figures[name] = js(p) if os.path.exists(p) else None
json.dump(figures, open(f"{out}/figures.json", "w"), indent=1)
with open(f"{out}/verdict.txt", "w") as f:
    f.write("\n".join(verdicts) + "\n")
print("\n".join(verdicts))
sys.exit(0 if all(v.startswith("PASS") for v in verdicts) else 1)
EOF
log "results in $out (samples.csv, verdict.txt, figures.json)"
exit "$rc"
