#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying and testing
# profiles/slurm (CI runs it before the tests). Root, Debian; idempotent: a
# second call finds the daemons up and the configuration unchanged and only
# waits for the node.
#
#   bash tools/slurm_cluster.sh [MPI_DEFAULT]
#
# MPI_DEFAULT is slurm.conf's MpiDefault: `none` (Slurm's own default) unless
# given, e.g. `pmix` to try a site that sets it.
#
# What it installs and writes:
#   - apt packages slurm-wlm, munge and libpmix-dev (Debian's key /etc/munge/munge.key is
#     made by the package, or here with mungekey if missing);
#   - /etc/slurm/slurm.conf: one node named after this host (`hostname -s`) at
#     127.0.0.1, with the CPUs, sockets, cores and RealMemory slurmd reads
#     from the machine (`slurmd -C`); one partition `main` (the default);
#     proctrack/linuxproc and task/none (no cgroups needed), accounting off
#     (no slurmdbd: sacct has nothing, so the Snakemake plugin must ask
#     squeue, see profiles/slurm);
#   - state in /var/lib/slurm/{slurmctld,slurmd}, logs in
#     /var/log/slurm/{slurmctld,slurmd}.log, pid files in /run.
# Then it starts munged, slurmctld and slurmd (restarting the Slurm daemons
# when the configuration changed) and waits until `sinfo` shows the node idle.
set -euo pipefail

MPI_DEFAULT="${1:-none}"
CONF=/etc/slurm/slurm.conf
LOGS=/var/log/slurm
STATE=/var/lib/slurm

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "ok installed"; }

# libpmix-dev: slurmd opens PMIx once, when it starts, by its unversioned name
# (pmix2/lib/libpmix.so, which only the -dev package has); one started without
# it fails every `srun --mpi=pmix` step (profiles/slurm's MPI runs)
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null \
    || ! installed libpmix-dev; then
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 update -q
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -q \
        --no-install-recommends slurm-wlm munge libpmix-dev
    PMIX_ADDED=1
fi

# a daemon is up when its pid file names a live process of that program
running() {  # running PROGRAM PIDFILE
    [[ -s "$2" ]] && [[ "$(cat "/proc/$(cat "$2")/comm" 2>/dev/null)" == "$1" ]]
}

stop() {  # stop PROGRAM PIDFILE: only the process the pid file names
    if running "$1" "$2"; then
        local pid
        pid="$(cat "$2")"
        kill "$pid"
        for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
        echo "slurm_cluster: $1 (pid $pid) did not stop" >&2
        return 1
    fi
}

# munge: the credentials every Slurm daemon and client checks
if [[ ! -s /etc/munge/munge.key ]]; then
    mungekey --create --keyfile=/etc/munge/munge.key
fi
chown munge:munge /etc/munge/munge.key
chmod 0400 /etc/munge/munge.key
install -d -o munge -g munge -m 0755 /run/munge
if ! running munged /run/munge/munged.pid; then
    runuser -u munge -- /usr/sbin/munged
fi
munge -n | unmunge >/dev/null  # fails loudly if munge cannot round-trip a credential

NODE="$(hostname -s)"
# e.g. "CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=24151"
HARDWARE="$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]* //')"

install -d -o slurm -g slurm "$LOGS" "$STATE/slurmctld"
install -d "$STATE/slurmd"
NEW_CONF="$(mktemp)"
cat > "$NEW_CONF" <<EOF
# Written by tools/slurm_cluster.sh: a one-node cluster on $NODE.
ClusterName=failcast
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=slurm
AuthType=auth/munge
MpiDefault=$MPI_DEFAULT
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# accounting off: no slurmdbd, so no sacct
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# finished jobs stay visible to squeue/scontrol for this long (s)
MinJobAge=600
StateSaveLocation=$STATE/slurmctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=$LOGS/slurmctld.log
SlurmdLogFile=$LOGS/slurmd.log
NodeName=$NODE NodeAddr=127.0.0.1 $HARDWARE State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF

if ! cmp -s "$NEW_CONF" "$CONF" || [[ -n "${PMIX_ADDED:-}" ]]; then
    install -m 0644 "$NEW_CONF" "$CONF"
    stop slurmd /run/slurmd.pid
    stop slurmctld /run/slurmctld.pid
fi
rm -f "$NEW_CONF"

running slurmctld /run/slurmctld.pid || /usr/sbin/slurmctld
running slurmd /run/slurmd.pid || /usr/sbin/slurmd

for _ in $(seq 120); do
    state="$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null || true)"
    case "$state" in
        idle) echo "slurm_cluster: node $NODE idle ($HARDWARE, MpiDefault=$MPI_DEFAULT)"; exit 0 ;;
        down*|drain*) scontrol update NodeName="$NODE" State=RESUME 2>/dev/null || true ;;
    esac
    sleep 1
done
echo "slurm_cluster: node $NODE not idle after 120 s (state: '${state:-no answer}');" \
     "see $LOGS/slurmctld.log and $LOGS/slurmd.log" >&2
exit 1
