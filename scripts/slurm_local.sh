#!/usr/bin/env bash
# A single-node Slurm on localhost for tests and demos (`hils sweep --engine slurm`), from
# Debian's packages (slurmctld, slurmd, slurm-client, munge), with all of its configuration,
# state, sockets and logs in one directory, so it touches nothing of the machine's own Slurm
# or munge (docs/slurm_local.md).
#
#   scripts/slurm_local.sh start|stop|status|env
#
#   start    write the configuration (first start, or when nothing runs), start munged,
#            slurmctld and slurmd, wait until the node `localhost` is idle; prints the
#            SLURM_CONF=... line clients need. Idempotent: starts only what is not running.
#   stop     cancel the cluster's jobs, stop the daemons this script started (pid files) and
#            any slurmstepd left of them; leaves nothing running. Idempotent.
#   status   whether munged, slurmctld and slurmd run, and sinfo; exit 0 when all three run,
#            3 otherwise.
#   env      only the SLURM_CONF=... line.
#
# Environment: HILS_SLURM_DIR (default /tmp/hils-slurm-$UID), HILS_SLURM_TIMEOUT (seconds start
# waits for the node to be idle, default 60).
set -euo pipefail

dir=${HILS_SLURM_DIR:-/tmp/hils-slurm-$(id -u)}
timeout_s=${HILS_SLURM_TIMEOUT:-60}
conf="$dir/slurm.conf"
munge_sock="$dir/munge/munge.socket"
user=$(id -un)

die() { echo "slurm_local: $*" >&2; exit 1; }

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; }

need_tools() {
  local t missing=()
  for t in munged munge slurmctld slurmd sinfo squeue scancel sbatch; do
    command -v "$t" >/dev/null 2>&1 || missing+=("$t")
  done
  ((${#missing[@]} == 0)) ||
    die "missing ${missing[*]} (scripts/setup.sh installs slurmctld slurmd slurm-client munge)"
}

# pid of a daemon from its pid file when that process runs and is the named program.
running_pid() {  # name pidfile
  local pid
  [[ -s $2 ]] || return 1
  pid=$(<"$2")
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  [[ -r /proc/$pid/comm && $(<"/proc/$pid/comm") == "$1" ]] || return 1
  echo "$pid"
}

# TCP ports someone listens on (IPv4 and IPv6), from /proc: no ss or netstat needed.
listening_ports() {
  local f
  for f in /proc/net/tcp /proc/net/tcp6; do
    [[ -r $f ]] || continue
    awk 'NR > 1 && $4 == "0A" {n = split($2, a, ":"); print a[n]}' "$f" |
      while read -r hex; do echo $((16#$hex)); done
  done | sort -un
}

free_port_from() {  # first port >= $1 nobody listens on and not in the list $2
  local p=$1 taken
  taken=$(listening_ports)
  while grep -qx "$p" <<<"$taken" || [[ " $2 " == *" $p "* ]]; do p=$((p + 1)); done
  echo "$p"
}

write_config() {
  mkdir -p "$dir"
  chmod 0700 "$dir"
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" "$dir/run" "$dir/tmp"
  chmod 0755 "$dir/munge"   # munged wants its socket's directories searchable by all
  if [[ ! -s $dir/munge/munge.key ]]; then
    (umask 077 && head -c 1024 /dev/urandom >"$dir/munge/munge.key")
  fi
  chmod 0600 "$dir/munge/munge.key"

  # The machine as slurmd sees it (CPUs, sockets, cores, threads, RealMemory), so the node is not
  # drained for advertising more than it has.
  local hw ctld_port slurmd_port
  hw=$(slurmd -C 2>/dev/null | sed -n 's/^NodeName=[^ ]* //p' | head -1)
  [[ $hw == *CPUs=* && $hw == *RealMemory=* ]] || die "slurmd -C did not describe this machine: '$hw'"
  # Slurm's defaults (6817, 6818) unless taken, e.g. by the machine's own Slurm.
  ctld_port=$(free_port_from 6817 "")
  slurmd_port=$(free_port_from 6818 "$ctld_port")
  : >"$dir/plugstack.conf"
  cat >"$conf" <<EOF
# Written by scripts/slurm_local.sh: a single-node Slurm on localhost, all state in $dir.
ClusterName=hils
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
TmpFS=$dir/tmp
PlugStackConfig=$dir/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# Start the next array task as soon as one ends: with the defaults the main scheduler started
# \`hils sweep\`'s tasks in passes 3 s apart (17.3 s for 12 tasks of 0.3 s on 2 CPUs), with
# these 1 s apart (5.5 s); docs/sweep.md, On Slurm.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MpiDefault=none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=10
NodeName=localhost NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=hils Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

# slurmd 22.05 initialises its cgroup plugin even with proctrack/linuxproc and task/none.
cgroup_hint() {
  grep -q 'cgroup' "$1" 2>/dev/null || return 0
  printf '\n(slurmd needs the cgroup filesystem mounted on /sys/fs/cgroup, even with no cgroup\n plugins configured; in a chroot: mount --rbind /sys/fs/cgroup ROOT/sys/fs/cgroup)'
}

conf_line() { echo "SLURM_CONF=$conf"; }

node_state() { SLURM_CONF=$conf sinfo -h -N -n localhost -o '%T' 2>/dev/null | head -1; }

start() {
  need_tools
  local pid t0 state ctld_state=-i
  if ! running_pid munged "$dir/munge/munged.pid" >/dev/null &&
     ! running_pid slurmctld "$dir/run/slurmctld.pid" >/dev/null &&
     ! running_pid slurmd "$dir/run/slurmd.pid" >/dev/null; then
    write_config   # nothing runs: (re)write, so the ports are free now
    ctld_state=-c
  fi
  [[ -s $conf ]] || die "no $conf while some daemon runs; run: $0 stop; $0 start"

  if ! running_pid munged "$dir/munge/munged.pid" >/dev/null; then
    rm -f "$munge_sock" "$munge_sock.lock"
    # --force: munged refuses a socket behind a directory others cannot search, and $dir is
    # 0700 (only this user's processes may authenticate); with it, that is a warning.
    munged --force --socket="$munge_sock" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
      --seed-file="$dir/munge/munged.seed" ||
      die "munged did not start; see $dir/log/munged.log: $(tail -3 "$dir/log/munged.log" 2>/dev/null)"
  fi
  t0=$SECONDS
  until munge -n --socket="$munge_sock" 2>/dev/null | unmunge --socket="$munge_sock" >/dev/null 2>&1; do
    ((SECONDS - t0 < 10)) || die "munged does not answer on $munge_sock; see $dir/log/munged.log"
    sleep 0.2
  done

  if ! running_pid slurmctld "$dir/run/slurmctld.pid" >/dev/null; then
    # A fresh cluster (-c: no jobs of an earlier session come back), or -i: a controller that
    # died while slurmd ran resumes from whatever state it can read.
    SLURM_CONF=$conf slurmctld -f "$conf" "$ctld_state" ||
      die "slurmctld did not start; see $dir/log/slurmctld.log: $(tail -3 "$dir/log/slurmctld.log" 2>/dev/null)"
  fi
  if ! running_pid slurmd "$dir/run/slurmd.pid" >/dev/null; then
    SLURM_CONF=$conf slurmd -f "$conf" -N localhost ||
      die "slurmd did not start; see $dir/log/slurmd.log: $(tail -3 "$dir/log/slurmd.log" 2>/dev/null)"
  fi

  t0=$SECONDS
  while :; do
    state=$(node_state || true)
    case "$state" in
      idle|mixed|allocated|completing) break ;;
    esac
    for pid in munged:munge/munged.pid slurmctld:run/slurmctld.pid slurmd:run/slurmd.pid; do
      running_pid "${pid%%:*}" "$dir/${pid#*:}" >/dev/null ||
        die "${pid%%:*} exited while starting; see $dir/log/${pid%%:*}.log:
$(tail -5 "$dir/log/${pid%%:*}.log" 2>/dev/null)$(cgroup_hint "$dir/log/${pid%%:*}.log")"
    done
    if ((SECONDS - t0 >= timeout_s)); then
      die "node localhost not idle after ${timeout_s} s (state '${state:-no answer}'); see $dir/log/slurmctld.log and $dir/log/slurmd.log:
$(tail -5 "$dir/log/slurmctld.log" 2>/dev/null)
$(tail -5 "$dir/log/slurmd.log" 2>/dev/null)"
    fi
    sleep 0.5
  done
  echo "slurm_local: running in $dir (node localhost $state); for clients:" >&2
  conf_line
}

# Processes left of this cluster: a slurm daemon or slurmstepd holding a file in $dir open (the
# step daemon of a job, or a daemon whose pid file is gone), every descendant of those, and any
# process whose environment names this cluster's SLURM_CONF (a job's orphans).
strays() {
  local pid link roots=() ancestors=" " q=$$ stat
  # This script and its callers are never strays (a caller may be a job itself).
  while [[ $q =~ ^[0-9]+$ && $q != 0 ]]; do
    ancestors+="$q "
    { stat=$(<"/proc/$q/stat"); } 2>/dev/null || break
    read -r _ q _ <<<"${stat##*) }"
  done
  # One pass each over /proc (a few processes, not one per process: the machine may run many).
  while IFS=: read -r path _; do
    pid=${path#/proc/}; pid=${pid%%/*}
    for link in /proc/"$pid"/fd/* /proc/"$pid"/cwd; do
      [[ $(readlink "$link" 2>/dev/null) == "$dir"/* ]] && { roots+=("$pid"); break; }
    done
  done < <(grep -HxE 'slurmstepd|slurmd|slurmctld|munged' /proc/[0-9]*/comm 2>/dev/null || true)
  while read -r path; do
    pid=${path#/proc/}; pid=${pid%%/*}
    [[ $ancestors == *" $pid "* ]] && continue
    grep -qz '^SLURM_JOB_ID=' "$path" 2>/dev/null && roots+=("$pid")
  done < <(grep -lzxF "SLURM_CONF=$conf" /proc/[0-9]*/environ 2>/dev/null || true)
  ((${#roots[@]})) || return 0
  # The roots and their descendants, from every process's "pid (comm) state ppid ...".
  cat /proc/[0-9]*/stat 2>/dev/null | awk -v roots="${roots[*]}" -v anc="$ancestors" '
    { rest = $0; sub(/.*\) /, "", rest); split(rest, f, " "); parent[$1] = f[2]; order[NR] = $1 }
    END {
      n = split(roots, r, " "); for (i = 1; i <= n; i++) keep[r[i]] = 1
      do { added = 0
        for (i = 1; i <= NR; i++) { q = order[i]
          if (!(q in keep) && (parent[q] in keep)) { keep[q] = 1; added = 1 } }
      } while (added)
      for (q in keep) if (index(anc, " " q " ") == 0) print q
    }'
}

kill_and_wait() {  # grace_s pids...: TERM, then KILL after grace_s
  local t0 pid alive grace=$1
  shift
  (($#)) || return 0
  kill -TERM "$@" 2>/dev/null || true
  t0=$SECONDS
  while :; do
    alive=()
    for pid in "$@"; do [[ -d /proc/$pid ]] && alive+=("$pid"); done
    ((${#alive[@]})) || return 0
    if ((SECONDS - t0 >= grace)); then
      kill -KILL "${alive[@]}" 2>/dev/null || true
      sleep 0.2
      return 0
    fi
    sleep 0.2
  done
}

stop() {
  local pid pids=()
  [[ -d $dir ]] || { echo "slurm_local: nothing in $dir" >&2; return 0; }
  if [[ -s $conf ]] && running_pid slurmctld "$dir/run/slurmctld.pid" >/dev/null; then
    SLURM_CONF=$conf scancel --quiet --full --user="$user" 2>/dev/null || true
  fi
  # slurmd first (it ends its steps), then the controller, then munged that both use.
  for d in slurmd:run/slurmd.pid slurmctld:run/slurmctld.pid; do
    if pid=$(running_pid "${d%%:*}" "$dir/${d#*:}"); then kill_and_wait 10 "$pid"; fi
  done
  mapfile -t pids < <(strays | grep -v -x -f <(running_pid munged "$dir/munge/munged.pid" || true) || true)
  kill_and_wait 2 "${pids[@]}"
  if pid=$(running_pid munged "$dir/munge/munged.pid"); then kill_and_wait 10 "$pid"; fi
  mapfile -t pids < <(strays)
  kill_and_wait 2 "${pids[@]}"
  mapfile -t pids < <(strays)
  ((${#pids[@]} == 0)) || die "processes still hold $dir open after stop: ${pids[*]}"
  rm -f "$dir"/run/*.pid "$dir/munge/munged.pid" "$munge_sock" "$munge_sock.lock"
  echo "slurm_local: stopped (state kept in $dir)" >&2
}

status() {
  local all=0 d pid
  for d in munged:munge/munged.pid slurmctld:run/slurmctld.pid slurmd:run/slurmd.pid; do
    if pid=$(running_pid "${d%%:*}" "$dir/${d#*:}"); then
      echo "${d%%:*}: running (pid $pid)"
    else
      echo "${d%%:*}: not running"
      all=3
    fi
  done
  if [[ -s $conf ]]; then
    conf_line
    if running_pid slurmctld "$dir/run/slurmctld.pid" >/dev/null; then
      SLURM_CONF=$conf sinfo 2>&1 || true
    fi
  else
    echo "no configuration in $dir (never started)"
  fi
  return "$all"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) [[ -s $conf ]] || die "not configured; run: $0 start"; conf_line ;;
  -h|--help) usage ;;
  *) usage >&2; exit 2 ;;
esac
