#!/usr/bin/env bash
# Stands up a single-node Slurm cluster on this machine, for tests (CI runs it from .ci/run)
# and for trying scripts/slurm-capture.sh by hand:
#
#   bash scripts/slurm-up.sh      # as root; no systemd needed
#   bash scripts/slurm-down.sh    # stops what slurm-up.sh started (by PID)
#
# Installs Debian's slurm-wlm and munge if they are missing, creates a munge key if there is
# none, starts munged (unless one already answers), writes a minimal slurm.conf for this host
# (all its CPUs and memory, one partition `debug`) into $SLURM_UP_DIR (default
# /tmp/peristome-slurm, with the state, spool and log files), links /etc/slurm/slurm.conf to it
# when that is free, starts slurmctld and slurmd, and waits until the node is idle. Everything
# listens on 127.0.0.1 only.
set -euo pipefail

dir=${SLURM_UP_DIR:-/tmp/peristome-slurm}
conf=$dir/slurm.conf
host=$(hostname -s)
die() { echo "slurm-up: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "run as root (it installs packages and starts daemons)"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    echo "slurm-up: installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

# Already up (an earlier slurm-up.sh): nothing to do.
if [ -f "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null \
    && [ -f "$dir/slurmd.pid" ] && kill -0 "$(cat "$dir/slurmd.pid")" 2>/dev/null \
    && [ "$(SLURM_CONF=$conf sinfo -h -n "$host" -o %T 2>/dev/null)" = idle ]; then
    echo "slurm-up: already running (node $host idle; config $conf)"
    exit 0
fi
# Pid files of daemons still running but not healthy: leave them to slurm-down.sh. Those of
# daemons gone (a machine reused after a kill) are stale.
for name in slurmctld slurmd; do
    if [ -s "$dir/$name.pid" ]; then
        if kill -0 "$(cat "$dir/$name.pid")" 2>/dev/null; then
            die "$name from an earlier slurm-up.sh is running (pid $(cat "$dir/$name.pid")) but the node is not idle: run bash scripts/slurm-down.sh first"
        fi
        rm -f "$dir/$name.pid"
    fi
done

mkdir -p "$dir/state" "$dir/spool"

# munge: the key, then the daemon (as the munge user, as its package intends).
key=/etc/munge/munge.key
if [ ! -s "$key" ]; then
    echo "slurm-up: creating $key"
    mkdir -p /etc/munge
    if command -v mungekey >/dev/null; then
        mungekey --create --keyfile="$key"
    else
        dd if=/dev/urandom of="$key" bs=1 count=1024 status=none
    fi
fi
chown munge:munge "$key" /etc/munge
chmod 0400 "$key"
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    echo "slurm-up: munged already answers; using it"
else
    install -d -o munge -g munge -m 0755 /run/munge
    install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
    runuser -u munge -- /usr/sbin/munged
    for _ in $(seq 50); do
        [ -s /run/munge/munged.pid ] && munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.1
    done
    munge -n | unmunge >/dev/null || die "munged did not start (see /var/log/munge/munged.log)"
    cp /run/munge/munged.pid "$dir/munged.pid"
fi

# The node as slurmd sees it (so the config never claims more than there is).
cpus=$(nproc)
memory=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n1)
[ -n "$memory" ] || memory=$(( $(sed -n 's/^MemTotal: *\([0-9]*\) kB/\1/p' /proc/meminfo) / 1024 ))

cat >"$conf" <<CONF
# Written by scripts/slurm-up.sh: a single-node cluster on $host for tests.
ClusterName=peristome
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
KillWait=10
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF

# The client commands (sbatch, sinfo, ...) read /etc/slurm/slurm.conf unless SLURM_CONF is set.
mkdir -p /etc/slurm
if [ ! -e /etc/slurm/slurm.conf ] || [ "$(readlink /etc/slurm/slurm.conf)" = "$conf" ]; then
    ln -sfn "$conf" /etc/slurm/slurm.conf
    touch "$dir/linked-etc"
    hint=""
else
    hint=" (/etc/slurm/slurm.conf is another cluster's: export SLURM_CONF=$conf)"
fi
export SLURM_CONF=$conf

slurmctld -c -f "$conf"
slurmd -f "$conf"

# Bounded wait for the node to come up idle.
state=""
for _ in $(seq 120); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.5
done
if [ "$state" != idle ]; then
    echo "slurm-up: node $host is '${state:-not known}' after 60 s, not idle" >&2
    sinfo -R 2>/dev/null >&2 || true
    for log in "$dir/slurmctld.log" "$dir/slurmd.log"; do
        echo "--- $log" >&2
        tail -n 20 "$log" >&2 2>/dev/null || true
    done
    exit 1
fi
echo "slurm-up: node $host idle with $cpus CPUs and $memory MB; config $conf$hint"
