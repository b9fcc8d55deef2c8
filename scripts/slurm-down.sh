#!/usr/bin/env bash
# Stops the single-node Slurm that scripts/slurm-up.sh started: slurmd, slurmctld and munged
# (only if slurm-up.sh started it), each by the PID in its pid file; removes the
# /etc/slurm/slurm.conf link if slurm-up.sh made it. The logs stay in $SLURM_UP_DIR.
set -uo pipefail

dir=${SLURM_UP_DIR:-/tmp/peristome-slurm}

stop() { # NAME PIDFILE
    local name=$1 file=$2 pid
    [ -s "$file" ] || return 0
    pid=$(cat "$file")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        for _ in $(seq 100); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            echo "slurm-down: $name (pid $pid) ignored SIGTERM for 10 s: killing it" >&2
            kill -KILL "$pid" 2>/dev/null
        fi
        echo "slurm-down: stopped $name (pid $pid)"
    fi
    rm -f "$file"
}

stop slurmd "$dir/slurmd.pid"
stop slurmctld "$dir/slurmctld.pid"
stop munged "$dir/munged.pid"
if [ -e "$dir/linked-etc" ]; then
    [ "$(readlink /etc/slurm/slurm.conf)" = "$dir/slurm.conf" ] && rm -f /etc/slurm/slurm.conf
    rm -f "$dir/linked-etc"
fi
exit 0
