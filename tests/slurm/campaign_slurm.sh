#!/usr/bin/env bash
# A campaign on a real Slurm (issue 27): brings up a single-node Slurm on
# localhost (munged, slurmctld, slurmd from Debian's munge and slurm-wlm),
# submits `kestrel campaign --shard` as an array job, merges the shards with
# a dependent job, and checks that the merge equals the same campaign flown
# on one machine: the same rows, aggregates and run configs. The daemons are
# stopped on exit. A daemon that cannot start is a failure, not a skip.
#
# Usage: campaign_slurm.sh KESTREL SOURCE_DIR WORK_DIR   (as root)
set -euo pipefail
KESTREL=$(readlink -f "$1")
SOURCE=$(readlink -f "$2")
WORK=$3
CAMPAIGN=$SOURCE/configs/campaign/smoke.yaml  # two generated worlds, seconds per flight
SEEDS=2 SHARDS=2                                # 4 runs: 2 per array task

# Daemon state in a short path (a Unix socket path is at most 107 bytes).
RUN=$(mktemp -d /tmp/kestrel-slurm.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$RUN"
}
trap cleanup EXIT

fail() {
  echo "FAIL: $*"
  for f in "$RUN"/log/* "$WORK"/slurm-*.out; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }
  done
  exit 1
}

for tool in munged mungekey munge slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || fail "$tool not found: install Debian's slurm-wlm and munge (tools/setup.sh)"
done
[ "$(id -u)" -eq 0 ] || fail "must run as root: slurmd starts each job as its submitting user"
[ -f "$CAMPAIGN" ] || fail "no $CAMPAIGN"
rm -rf "$WORK"
mkdir -p "$WORK" "$RUN"/{munge,state,spool,log}
WORK=$(readlink -f "$WORK")
chmod 755 "$RUN" "$RUN/munge"  # munged wants its socket reachable by all

# Ports nobody listens on.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

# munge: a fresh key, its own socket.
mungekey -c -k "$RUN/munge/munge.key" || fail "mungekey could not create a key"
munged -F --force -S "$RUN/munge/socket" --key-file "$RUN/munge/munge.key" --log-file "$RUN/log/munged.log" \
  --pid-file "$RUN/munge/munged.pid" --seed-file "$RUN/munge/seed" >"$RUN/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$RUN/munge/socket" ] && break; sleep 0.1; done
munge -S "$RUN/munge/socket" -n | unmunge -S "$RUN/munge/socket" >/dev/null || fail "munged did not start"

# Slurm: one node, this machine, jobs tracked by process tree (no cgroups).
CPUS=$(nproc)
MEM_MB=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
export SLURM_CONF=$RUN/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=kestrel-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$RUN/munge/socket
StateSaveLocation=$RUN/state
SlurmdSpoolDir=$RUN/spool
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$RUN/log/slurmctld.log
SlurmdLogFile=$RUN/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i >"$RUN/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost >"$RUN/log/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 120); do
  state=$(sinfo -h -N -n localhost -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the Slurm node is not idle after 60 s (state '${state}')"
echo "slurm: node localhost idle, $CPUS CPUs (slurmctld :$CTLD_PORT, slurmd :$SLURMD_PORT)"

# The array job: one shard per task, as docs/campaigns.md shows it.
cat >"$WORK/campaign.sbatch" <<EOF
#!/bin/bash
#SBATCH --job-name=kestrel-campaign
#SBATCH --array=0-$((SHARDS - 1))
#SBATCH --cpus-per-task=1
#SBATCH --output=$WORK/slurm-%A_%a.out
srun "$KESTREL" campaign "$CAMPAIGN" --seeds $SEEDS --resume \\
     --jobs "\$SLURM_CPUS_PER_TASK" --shard "\$SLURM_ARRAY_TASK_ID/$SHARDS" \\
     --out "$WORK/shard_\$SLURM_ARRAY_TASK_ID"
EOF
cd "$WORK"
array=$(timeout 900 sbatch --parsable --wait "$WORK/campaign.sbatch") || fail "the array job failed (sbatch --wait: $?)"
array=${array%%;*}
echo "slurm: array job $array done"
merge=$(timeout 300 sbatch --parsable --wait --dependency=afterok:"$array" --output="$WORK/slurm-merge-%j.out" \
  --wrap "'$KESTREL' campaign --merge $WORK/shard_* --out $WORK/merged") || fail "the merge job failed"
echo "slurm: merge job ${merge%%;*} done"

# The same campaign on one machine.
"$KESTREL" campaign "$CAMPAIGN" --seeds $SEEDS --jobs "$CPUS" --out "$WORK/single" >"$WORK/single.log" 2>&1 ||
  fail "the one-machine campaign failed: $(tail -n 5 "$WORK/single.log")"

python3 - "$WORK" "$SHARDS" "$SEEDS" <<'PY' || fail "the merge differs from the one-machine run"
import json, sys
from pathlib import Path
work, shards, seeds = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])

def load(d):
    return json.loads((work / d / "campaign.json").read_text())

def rows(j):
    # A run's folder and wall time are where and how fast it ran, not what it flew.
    return {(r["world"], r["seed"]): {k: v for k, v in r.items() if k not in ("dir", "wall_time_s")} for r in j["rows"]}

single, merged = load("single"), load("merged")
a, b = rows(single), rows(merged)
ok = True
if len(a) != 2 * seeds:
    print(f"the one-machine run has {len(a)} runs, expected {2 * seeds}"); ok = False
for s in range(shards):
    n = len(load(f"shard_{s}")["rows"])
    if n != len(a) // shards:
        print(f"shard {s} flew {n} runs, expected {len(a) // shards}"); ok = False
if a.keys() != b.keys():
    print(f"runs: merged {sorted(b)}, one machine {sorted(a)}"); ok = False
for key in sorted(a.keys() & b.keys()):
    if a[key] != b[key]:
        diff = {k: (a[key].get(k), b[key].get(k)) for k in a[key].keys() | b[key].keys() if a[key].get(k) != b[key].get(k)}
        print(f"run {key}: one machine vs merged {diff}"); ok = False
    # The run's draws (seed, hardware, wind, world): byte for byte the same config.
    world, seed = key
    cfg = (work / "single" / "runs" / world / str(seed) / "config.yaml").read_text()
    shard_cfgs = [p.read_text() for p in work.glob(f"shard_*/runs/{world}/{seed}/config.yaml")]
    if shard_cfgs != [cfg]:
        print(f"run {key}: the shard's config.yaml differs from the one machine's"); ok = False
def figures(agg):
    # Every aggregate but the wall time, which is the machine's, not the flights'.
    if isinstance(agg, dict):
        return {k: figures(v) for k, v in agg.items() if k != "wall_time_s"}
    return agg
if figures(single["aggregate"]) != figures(merged["aggregate"]):
    print(f"aggregates: one machine {figures(single['aggregate'])}, merged {figures(merged['aggregate'])}"); ok = False
print(f"merge of {shards} Slurm shards equals the one-machine run: {len(a)} runs" if ok else "")
sys.exit(0 if ok else 1)
PY
for s in $(seq 0 $((SHARDS - 1))); do
  [ -f "$WORK/slurm-${array}_$s.out" ] || fail "no Slurm output of array task $s"
done
echo "1 passed, 0 failed"
