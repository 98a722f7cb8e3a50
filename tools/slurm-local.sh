#!/usr/bin/env bash
# slurm-local.sh start|stop|status — a throwaway one-node Slurm cluster for tests.
# Needs root and Debian's slurm-wlm + munge. State, logs and slurm.conf live in
# $OVALLAB_SLURM_DIR (default /tmp/ovallab-slurm). OVALLAB_SLURM_ACCT=1 adds real
# accounting (sacct) via slurmdbd + a private MariaDB (apt: slurmdbd mariadb-server).
# Exits non-zero with the cause on stderr when Slurm cannot start, so a test can skip.
set -euo pipefail

DIR=${OVALLAB_SLURM_DIR:-/tmp/ovallab-slurm}
PORT=${OVALLAB_SLURM_PORT:-6817}   # slurmctld; slurmd +1, slurmdbd +2, MariaDB +3
ACCT=${OVALLAB_SLURM_ACCT:-0}
CONF=$DIR/etc/slurm.conf
NODE=$(hostname -s)
export SLURM_CONF=$CONF            # every Slurm command (and slurmdbd) reads our conf dir

die() { echo "slurm-local: $*" >&2; exit 1; }
alive() { [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }
logtail() { for f in "$@"; do [[ -s $f ]] && { echo "--- $f"; tail -n 15 "$f"; }; done >&2 || true; }
# on a failed start: show why, and leave no half-started daemons behind
fail() { logtail "$DIR"/log/*.log; stop_all >/dev/null; die "$*"; }
need() { local c; for c in "$@"; do command -v "$c" >/dev/null || die "'$c' not found: $PKGS"; done; }
waitfor() { local _; for _ in $(seq 60); do "$@" >/dev/null 2>&1 && return 0; sleep 0.5; done; return 1; }
node_state() { sinfo -h -n "$NODE" -o %t 2>/dev/null | head -n1; }
# exact match: a trailing '*' (idle*) means slurmd is not responding
ready() { [[ $1 =~ ^(idle|mix|alloc)$ ]]; }
munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }
sql() { mariadb -S "$DIR/run/mysqld.sock" -e "$1"; }

write_conf() {
  # Node line from slurmd's own probe, so CPUs/memory match what slurmd will
  # register; a larger configured RealMemory would drain the node.
  local hw; hw=$(slurmd -C 2>/dev/null | head -n1 | sed 's/^NodeName=[^ ]* //')
  [[ $hw == *CPUs=* ]] || die "'slurmd -C' could not probe this machine's CPUs/memory"
  mkdir -p "$DIR"/{etc,state,spool,log,run}
  local acct=none; ((ACCT)) && acct="slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$((PORT + 2))"
  cat >"$CONF" <<EOF
ClusterName=ovallab
# addresses pinned to loopback: the short hostname may not resolve
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
# no cgroups: they are often missing or read-only in containers
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
# without slurmdbd, sacct fails and Snakemake falls back to scontrol;
# jobcomp/filetxt keeps a one-line record per finished job either way
AccountingStorageType=accounting_storage/$acct
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# without a default, a job with no --mem takes the whole node's memory
DefMemPerCPU=1000
ReturnToService=2
MailProg=/bin/true
# keep finished jobs visible to scontrol (Snakemake's fallback) for 10 min
MinJobAge=600
NodeName=$NODE NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  ((ACCT)) || return 0
  # slurmdbd insists on a 0600 file owned by SlurmUser
  install -m 0600 /dev/stdin "$DIR/etc/slurmdbd.conf" <<EOF
DbdAddr=127.0.0.1
DbdHost=localhost
DbdPort=$((PORT + 2))
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$((PORT + 3))
StorageUser=slurm
StoragePass=slurm
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
EOF
}

start_munge() {
  munge_ok && return 0   # reuse a munged already running (system service or earlier start)
  local key=/etc/munge/munge.key
  [[ -s $key ]] || mungekey --create --keyfile="$key" 2>/dev/null ||
    dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
  # munged refuses a key that others can read or that it does not own
  chown munge:munge "$key"; chmod 0400 "$key"
  # /run/munge is normally made by systemd-tmpfiles, which does not run here
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- munged >"$DIR/log/munged.log" 2>&1 || fail "munged failed to start"
  touch "$DIR/run/munged.ours"
  waitfor munge_ok || fail "munged started but 'munge -n | unmunge' fails"
}

start_acct() {  # private MariaDB (TCP on loopback) -> slurmdbd -> cluster/account rows
  if ! alive "$DIR/run/mariadb.pid"; then
    [[ -d $DIR/db/mysql ]] || mariadb-install-db --user=root --datadir="$DIR/db" --skip-test-db \
      >"$DIR/log/mariadb-install.log" 2>&1 || fail "mariadb-install-db failed"
    setsid -f mariadbd --user=root --datadir="$DIR/db" --socket="$DIR/run/mysqld.sock" \
      --port=$((PORT + 3)) --bind-address=127.0.0.1 --skip-log-bin \
      --pid-file="$DIR/run/mariadb.pid" --log-error="$DIR/log/mariadb.log" </dev/null >/dev/null 2>&1
    waitfor sql 'select 1' || fail "MariaDB did not start"
  fi
  sql "CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY 'slurm';
       GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';"
  alive "$DIR/run/slurmdbd.pid" || slurmdbd || fail "slurmdbd failed to start"
  waitfor sacctmgr -n list cluster || fail "slurmdbd not answering sacctmgr"
  # 'add' of an existing row exits non-zero: fine on a restart
  sacctmgr -i add cluster ovallab >/dev/null || true
  sacctmgr -i add account ovallab Cluster=ovallab >/dev/null || true
  sacctmgr -i add user root Account=ovallab DefaultAccount=ovallab >/dev/null || true
}

start() {
  [[ $(id -u) == 0 ]] || die "must run as root (slurmd has to switch to job users)"
  PKGS="apt-get install -y slurm-wlm munge"; need munged munge unmunge slurmctld slurmd sinfo sbatch runuser
  PKGS="apt-get install -y slurmdbd mariadb-server"; ((ACCT == 0)) || need slurmdbd mariadbd mariadb-install-db sacctmgr
  if alive "$DIR/run/slurmctld.pid" && alive "$DIR/run/slurmd.pid" && ready "$(node_state)"; then
    echo "slurm-local: already running"; usage; return 0
  fi
  alive "$DIR/run/slurmctld.pid" || alive "$DIR/run/slurmd.pid" || write_conf
  start_munge
  local t0=$SECONDS d i st=""
  ((ACCT == 0)) || start_acct   # before slurmctld, which registers with slurmdbd
  for d in slurmctld slurmd; do
    alive "$DIR/run/$d.pid" && continue
    rm -f "$DIR/run/$d.pid"   # a stale pid file would fool the liveness check below
    # slurmctld -i: ignore unreadable state left by an earlier, killed run
    if [[ $d == slurmctld ]]; then slurmctld -i -f "$CONF" || fail "slurmctld failed to start"
    else slurmd -f "$CONF" -N "$NODE" || fail "slurmd failed to start"; fi
  done
  for i in $(seq 60); do
    st=$(node_state); ready "$st" && break
    sleep 1
    # each daemon writes its pid file within a second of forking; a missing
    # or dead one after 3 s means it died (bad config, port in use, ...)
    for d in slurmctld slurmd; do
      if ((i >= 3)) && ! alive "$DIR/run/$d.pid"; then fail "$d exited during startup (see $DIR/log/$d.log)"; fi
    done
    # a node left down/drained by an earlier run is fine to resume
    if [[ $st == down* || $st == drain* ]]; then scontrol update nodename="$NODE" state=resume || true; fi
  done
  ready "$st" || fail "node $NODE not idle after 60 s (state '${st:-no answer from slurmctld}')"
  echo "slurm-local: node $NODE idle after $((SECONDS - t0)) s (accounting: $( ((ACCT)) && echo slurmdbd || echo none))"
  usage
}

usage() {
  cat <<EOF
Use it with:
  export SLURM_CONF=$CONF USER=\${USER:-\$(id -un)}   # snakemake --slurm needs \$USER
  sbatch -o $DIR/%A_%a.out --array=0-3 --wrap 'echo task \$SLURM_ARRAY_TASK_ID'
  snakemake --slurm -j 2 --max-status-checks-per-second 1 --default-resources slurm_partition=debug runtime=10
Stop with: $0 stop
EOF
}

stop_pid() {  # TERM, wait up to 10 s, then KILL
  local p; if alive "$1"; then p=$(cat "$1"); kill "$p" || true
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    if kill -0 "$p" 2>/dev/null; then kill -9 "$p" || true; fi; fi
  rm -f "$1"
}

stop_all() {
  local d
  for d in slurmd slurmctld slurmdbd mariadb; do stop_pid "$DIR/run/$d.pid"; done
  # munged may be a system service: only stop the one this script started
  if [[ -e $DIR/run/munged.ours ]]; then stop_pid /run/munge/munged.pid; rm -f "$DIR/run/munged.ours"; fi
  echo "slurm-local: stopped"
}

case ${1:-} in
  start) start ;;
  stop) stop_all ;;
  status)
    [[ -f $CONF ]] || die "not configured ($CONF missing); run: $0 start"
    sinfo || die "slurmctld not answering (see $DIR/log/slurmctld.log)"
    squeue ;;
  *) echo "usage: $0 start|stop|status  (env: OVALLAB_SLURM_DIR, OVALLAB_SLURM_PORT, OVALLAB_SLURM_ACCT=1)" >&2; exit 2 ;;
esac
