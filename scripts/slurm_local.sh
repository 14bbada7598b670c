#!/usr/bin/env bash
# A private single-node Slurm on this machine, for testing `uwme-sim sweep --emit slurm`
# for real (tests/app/test_sweep_slurm.sh): Debian's slurmctld + slurmd + munge, started
# by hand (no systemd needed), with a generated configuration and all state in one
# folder. Nothing under /etc is changed; the system's own munge/Slurm, if any, is untouched.
#
#   <dir> = $UWME_SLURM_DIR, or <cache>/slurm   (<cache>: see docs/building.md)
#   <dir>/slurm.conf   one node (this host, its CPUs and memory from `slurmd -C`), one
#                      partition, no accounting, no cgroups (proctrack/linuxproc,
#                      task/none), AuthType=auth/munge with a private munged and key
#                      (its socket in a fresh folder under /run: munged wants every
#                      folder above its socket searchable by all, which /root is not)
#   <dir>/log/         the daemons' logs
#
# Usage: slurm_local.sh start|stop|status|env
#   start    installs slurmctld, slurmd, slurm-client and munge when missing (apt-get),
#            starts munged, slurmctld and slurmd, waits until the node is idle and
#            prints the configuration's path (for SLURM_CONF) as the last line of stdout.
#            Already running: only prints it. Fails with one line (and stops what it
#            started) when the node is not idle within $UWME_SLURM_TIMEOUT seconds (30).
#   stop     cancels the cluster's jobs and stops the three daemons (by their pid files).
#   status   exit 0 and the node's state when the controller answers, else exit 1.
#   env      prints `export SLURM_CONF=<dir>/slurm.conf`: eval "$(slurm_local.sh env)".
# Environment: UWME_SLURM_DIR, UWME_SLURM_PORT (slurmctld's port, 6817; slurmd uses the
#   next one), UWME_SLURM_TIMEOUT, UWME_CACHE_DIR. Run as root (the daemons run as root;
#   jobs run as the submitting user).
set -euo pipefail

UWME_SCRIPT_NAME="slurm_local.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"

readonly SLURM_PACKAGES=(slurmctld slurmd slurm-client munge)
dir="${UWME_SLURM_DIR:-$(uwme_cache_dir)/slurm}"
port="${UWME_SLURM_PORT:-6817}"
timeout="${UWME_SLURM_TIMEOUT:-30}"
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

# Pid of daemon $1 (munged, slurmctld, slurmd) from its pid file when it is alive and
# still that program (a pid file can outlive its process and the pid be reused).
daemon_pid() {
  local pid state
  pid="$(cat "$dir/run/$1.pid" 2>/dev/null || true)"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  [[ "$(cat "/proc/$pid/comm" 2>/dev/null || true)" == "$1" ]] || return 1
  state="$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null || true)"
  [[ -n "$state" && "$state" != Z ]]
}

node_state() { sinfo -h -o %T 2>/dev/null | head -n 1; }

answers() { [[ -f "$conf" ]] && daemon_pid slurmctld && command -v sinfo >/dev/null && [[ -n "$(node_state)" ]]; }

stop_daemon() {
  local name="$1" pid i
  daemon_pid "$name" || { rm -f "$dir/run/$name.pid"; return 0; }
  pid="$(cat "$dir/run/$name.pid")"
  kill "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do daemon_pid "$name" || break; sleep 0.1; done
  if daemon_pid "$name"; then
    uwme_info "$name (pid $pid) did not stop in 10 s: killing it"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$dir/run/$name.pid"
}

do_stop() {
  local i
  if answers; then
    # Running jobs' slurmstepd would outlive slurmd: cancel them first.
    squeue -h -o %A 2>/dev/null | xargs -r scancel 2>/dev/null || true
    for ((i = 0; i < 50; i++)); do [[ -z "$(squeue -h -o %A 2>/dev/null)" ]] && break; sleep 0.2; done
  fi
  stop_daemon slurmd
  stop_daemon slurmctld
  stop_daemon munged
  local sock
  sock="$(sed -n 's/^AuthInfo=socket=//p' "$conf" 2>/dev/null || true)"
  [[ "$sock" == */uwme-munge.*/munge.socket ]] && rm -rf "$(dirname "$sock")"
  return 0
}

# The last error a daemon logged, for the one-line failure.
last_error() {
  grep -hiE 'error|fatal' "$dir"/log/*.log 2>/dev/null | grep -viE 'pmix|state file|backup state' | tail -n 1
}

write_conf() {
  local node host
  # `slurmd -C`: "NodeName=<host> CPUs=... Boards=... SocketsPerBoard=... RealMemory=..."
  node="$(slurmd -C 2>/dev/null | head -n 1)"
  [[ "$node" == NodeName=* ]] || uwme_die "slurmd -C printed no node line (got '${node}')"
  host="${node%% *}"; host="${host#NodeName=}"
  cat >"$conf" <<EOF
# Written by scripts/slurm_local.sh: a private single-node Slurm for tests.
ClusterName=uwme
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=uwme Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

do_start() {
  local i s t0
  if answers; then
    uwme_info "already running: node $(node_state) ($conf)"
    printf '%s\n' "$conf"
    return 0
  fi
  [[ "$(id -u)" == 0 ]] || uwme_die "needs root (the daemons run as root; jobs run as the submitting user)"
  local missing=() pkg
  for pkg in "${SLURM_PACKAGES[@]}"; do
    [[ "$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)" == "install ok installed" ]] || missing+=("$pkg")
  done
  if ((${#missing[@]})); then
    local sys_pid=/run/munge/munged.pid had_munged=0
    [[ -s "$sys_pid" ]] && kill -0 "$(cat "$sys_pid")" 2>/dev/null && had_munged=1
    uwme_info "installing ${missing[*]}"
    uwme_install_deps "${SLURM_PACKAGES[@]}"
    # Without a policy-rc.d that forbids it (containers have one), munge's package
    # starts the system's munged (slurmctld's and slurmd's do not start without an
    # /etc/slurm/slurm.conf): not wanted, stop the one the install started.
    if ((!had_munged)) && [[ -s "$sys_pid" ]] && kill -0 "$(cat "$sys_pid")" 2>/dev/null; then
      uwme_info "stopping the system munged the package started (pid $(cat "$sys_pid"))"
      kill "$(cat "$sys_pid")" 2>/dev/null || true
    fi
  fi
  if (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || (exec 3<>"/dev/tcp/127.0.0.1/$((port + 1))") 2>/dev/null; then
    uwme_die "port $port or $((port + 1)) is in use (another Slurm?); set UWME_SLURM_PORT to a free one"
  fi
  t0=$SECONDS
  do_stop  # leftovers of an earlier start that did not finish
  rm -rf "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  local sockdir
  sockdir="$(mktemp -d "$([[ -w /run ]] && echo /run || echo "${TMPDIR:-/tmp}")/uwme-munge.XXXXXX")" \
    || uwme_die "cannot create a folder for munged's socket"
  chmod 755 "$sockdir"
  socket="$sockdir/munge.socket"
  [[ -s "$dir/munge.key" ]] || mungekey -c -b 1024 -k "$dir/munge.key" \
    || uwme_die "mungekey could not create $dir/munge.key"
  chmod 600 "$dir/munge.key"
  write_conf
  munged -S "$socket" --key-file="$dir/munge.key" --pid-file="$dir/run/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/run/munged.seed" \
    || uwme_die "munged did not start ($dir/log/munged.log)"
  if ! slurmctld || ! slurmd; then
    s="$(last_error)"; do_stop
    uwme_die "slurmctld/slurmd did not start: ${s:-see $dir/log/}"
  fi
  for ((i = 0; i < timeout * 5; i++)); do
    s="$(node_state)"
    [[ "$s" == idle ]] && break
    sleep 0.2
  done
  if [[ "$s" != idle ]]; then
    local why; why="$(last_error)"; do_stop
    uwme_die "the node is '${s:-not answering}' after ${timeout} s, not idle: ${why:-see $dir/log/}"
  fi
  uwme_info "single-node Slurm up in $((SECONDS - t0)) s: node idle, $conf"
  printf '%s\n' "$conf"
}

case "${1:-}" in
  start) do_start ;;
  stop) do_stop; uwme_info "stopped ($dir)" ;;
  status)
    if answers; then
      printf 'running: node %s, SLURM_CONF=%s\n' "$(node_state)" "$conf"
    else
      printf 'not running (%s)\n' "$dir"; exit 1
    fi ;;
  env) printf 'export SLURM_CONF=%q\n' "$conf" ;;
  -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0" ;;
  *) uwme_die "usage: slurm_local.sh start|stop|status|env" ;;
esac
