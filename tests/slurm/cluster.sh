#!/usr/bin/env bash
# Starts or stops a one-node Slurm cluster (munged, slurmctld, slurmd) whose state lives in
# STATE_DIR, for the Slurm executor's test. Needs Debian's slurmctld, slurmd, slurm-client
# and munge.
#   cluster.sh start STATE_DIR   on success prints the SLURM_CONF to export; exit 1 with the
#                                reason on stderr when the cluster cannot start
#   cluster.sh stop STATE_DIR    stops the daemons (idempotent)
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cmd="${1:-}"
state="${2:-}"
[ -n "$cmd" ] && [ -n "$state" ] || { echo "usage: $0 start|stop STATE_DIR" >&2; exit 2; }

fail() {
  echo "cluster.sh: $*" >&2
  for f in "$state"/log/*.log "$state"/munge/munged.log; do
    [ -f "$f" ] && { echo "--- last lines of $f" >&2; tail -n 5 "$f" >&2; }
  done
  "$0" stop "$state" >/dev/null 2>&1
  exit 1
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

stop_pid_file() {
  local f="$1"
  [ -f "$f" ] || return 0
  local pid
  pid="$(cat "$f" 2>/dev/null)"
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  fi
  rm -f "$f"
}

case "$cmd" in
  start)
    for p in munged slurmctld slurmd sbatch sinfo; do
      command -v "$p" >/dev/null || [ -x "/usr/sbin/$p" ] ||
        { echo "cluster.sh: $p not installed (Debian: munge, slurmctld, slurmd, slurm-client)" >&2; exit 1; }
    done
    export PATH="$PATH:/usr/sbin"
    # One start at a time: two tests starting clusters together would pick the same free ports.
    exec 9>"${TMPDIR:-/tmp}/wisp-slurm-cluster.lock"
    flock -w 120 9 || fail "another cluster.sh start holds the lock for 120 s"
    mkdir -p "$state"/munge "$state"/ctld "$state"/spool "$state"/log || fail "cannot create $state"
    chmod 700 "$state/munge"
    head -c 1024 /dev/urandom > "$state/munge/munge.key" && chmod 600 "$state/munge/munge.key"
    munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.sock" \
      --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" \
      --seed-file="$state/munge/munged.seed" 2>"$state/log/munged.err" ||
      fail "munged did not start: $(cat "$state/log/munged.err")"
    ctld_port=""; slurmd_port=""
    for p in $(seq 26817 2 26899); do
      if port_free "$p" && port_free "$((p + 1))"; then ctld_port=$p; slurmd_port=$((p + 1)); break; fi
    done
    [ -n "$ctld_port" ] || fail "no two free ports in 26817-26900"
    sed -e "s|@STATE@|$state|g" -e "s|@HOST@|$(hostname -s)|g" -e "s|@USER@|$(id -un)|g" \
        -e "s|@CPUS@|$(nproc)|g" -e "s|@CTLD_PORT@|$ctld_port|g" -e "s|@SLURMD_PORT@|$slurmd_port|g" \
        "$here/slurm.conf.in" > "$state/slurm.conf"
    export SLURM_CONF="$state/slurm.conf"
    slurmctld -f "$SLURM_CONF" 2>"$state/log/slurmctld.err" ||
      fail "slurmctld did not start: $(cat "$state/log/slurmctld.err")"
    slurmd -f "$SLURM_CONF" -N wispnode 2>"$state/log/slurmd.err" ||
      fail "slurmd did not start: $(cat "$state/log/slurmd.err")"
    for _ in $(seq 150); do
      [ "$(sinfo -h -N -o %T 2>/dev/null)" = "idle" ] && { echo "$SLURM_CONF"; exit 0; }
      sleep 0.2
    done
    fail "the node did not become idle in 30 s (sinfo: $(sinfo -h -N -o %T 2>&1))"
    ;;
  stop)
    [ -f "$state/slurm.conf" ] && SLURM_CONF="$state/slurm.conf" scancel --full -u "$(id -un)" 2>/dev/null
    stop_pid_file "$state/slurmd.pid"
    stop_pid_file "$state/slurmctld.pid"
    stop_pid_file "$state/munge/munged.pid"
    exit 0
    ;;
  *) echo "usage: $0 start|stop STATE_DIR" >&2; exit 2 ;;
esac
