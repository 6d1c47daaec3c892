#!/usr/bin/env bash
# End-to-end render-farm test on a real Slurm scheduler (issue 10).
#
#   scripts/slurm-test.sh [--snowfx BIN] [--scene SCENE] [--keep] [--smoke]
#
# 1. installs munge + slurm (slurmctld, slurmd, client) from Debian packages if
#    missing (needs root; idempotent);
# 2. starts a one-node cluster on 127.0.0.1 under a temporary folder (munge key,
#    slurm.conf, state, spool, logs all there; no systemd);
# 3. renders a 12-frame turntable locally, then with `snowfx farm submit`
#    in chunks of 3, cancels one array task on purpose, resubmits, and checks
#    that all 12 frames exist, are complete EXRs and are pixel-identical to the
#    local frames; prints wall time and the frames re-rendered after the kill;
# 4. stops every daemon it started (trap), whatever happens.
#
# --smoke: only start the cluster and run a trivial 3-task array job.
# Exits non-zero, loudly, when anything fails, including Slurm not starting.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
snowfx="${SNOWFX_BIN:-$root/build/bin/snowfx}"
scene="$root/tests/data/farm_turntable.json"
keep=0
smoke=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --snowfx) snowfx="$2"; shift 2 ;;
        --scene) scene="$2"; shift 2 ;;
        --keep) keep=1; shift ;;
        --smoke) smoke=1; shift ;;
        -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
        *) echo "slurm-test: unknown argument '$1'" >&2; exit 2 ;;
    esac
done

die() { echo "slurm-test: FAIL: $*" >&2; exit 1; }
log() { echo "slurm-test: $*" >&2; }

# ---- 1. packages -------------------------------------------------------------
[[ $(id -u) -eq 0 ]] || die "must run as root (munged/slurmd are started as root)"
need=()
command -v munged >/dev/null || need+=(munge)
command -v slurmctld >/dev/null || need+=(slurmctld)
command -v slurmd >/dev/null || need+=(slurmd)
command -v sbatch >/dev/null || need+=(slurm-client)
if [[ ${#need[@]} -gt 0 ]]; then
    log "installing ${need[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y --no-install-recommends "${need[@]}" >/dev/null 2>&1 ||
        { apt-get update >/dev/null && apt-get install -y --no-install-recommends "${need[@]}" >/dev/null; } ||
        die "could not install ${need[*]}"
fi
if [[ $smoke -eq 0 ]]; then
    [[ -x "$snowfx" ]] || die "snowfx executable not found at $snowfx (use --snowfx or SNOWFX_BIN)"
    [[ -f "$scene" ]] || die "scene not found: $scene"
fi

# ---- 2. a one-node cluster under a temporary folder ------------------------
tmp="$(mktemp -d /tmp/snowfx-slurm.XXXXXX)"
chmod 755 "$tmp"
pids=()
cleanup() {
    local rc=$?
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null || true
    done
    if [[ $rc -ne 0 ]]; then
        for f in "$tmp"/log/*.log; do
            [[ -f "$f" ]] && { echo "---- $f (last lines)" >&2; tail -n 15 "$f" >&2; }
        done
    fi
    if [[ $keep -eq 1 ]]; then log "kept $tmp"; else rm -rf "$tmp"; fi
    exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$tmp"/{etc,state,spool,log,run,munge}
chmod 755 "$tmp/munge"

# Two free TCP ports for slurmctld and slurmd (several runs may coexist).
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
    local p
    for _ in $(seq 200); do
        p=$((20000 + RANDOM % 20000))
        port_free "$p" && port_free $((p + 1)) && { echo "$p"; return; }
    done
    die "no free TCP port"
}
ctld_port="$(pick_port)"
slurmd_port=$((ctld_port + 1))

mungekey --create --keyfile="$tmp/munge/munge.key" --force >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge/munge.key"
munge_socket="$tmp/munge/munge.socket"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$munge_socket" \
    --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
    --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S "$munge_socket" ]] && break; sleep 0.1; done
[[ -S "$munge_socket" ]] || die "munged did not start"

host="$(hostname -s)"
cpus="$(nproc)"
node="snowfx-node"
export SLURM_CONF="$tmp/etc/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=snowfx-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=snowfx Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)

for _ in $(seq 100); do
    state="$(sinfo -h -n "$node" -o %T 2>/dev/null || true)"
    [[ "$state" == idle* ]] && break
    sleep 0.2
done
[[ "${state:-}" == idle* ]] || {
    cat "$tmp/log/slurmctld.out" "$tmp/log/slurmd.out" >&2 || true
    die "Slurm did not start (node state '${state:-none}')"
}
log "cluster up: $host ctld:$ctld_port slurmd:$slurmd_port cpus:$cpus under $tmp"

# Waits until every task of job $1 has left the queue.
wait_job() {
    local job="$1" limit="${2:-600}" t0=$SECONDS
    while squeue -h -j "$job" 2>/dev/null | grep -q .; do
        (( SECONDS - t0 < limit )) || die "job $job still queued after ${limit}s"
        sleep 0.5
    done
}

if [[ $smoke -eq 1 ]]; then
    job="$(sbatch --parsable --array=1-3 -o "$tmp/smoke_%a.out" --wrap 'echo task=$SLURM_ARRAY_TASK_ID')"
    wait_job "$job" 60
    for i in 1 2 3; do
        grep -qx "task=$i" "$tmp/smoke_$i.out" || die "array task $i did not run"
    done
    log "PASS (smoke): 3-task array job $job ran"
    exit 0
fi

# ---- 3. the turntable ---------------------------------------------------------
frames=1-12
chunk=3
local_dir="$tmp/local"
farm_dir="$tmp/farm"
mkdir -p "$local_dir" "$farm_dir" "$tmp/calibration"
pattern="frame.####.exr"
# Samples per pixel so that a frame takes ~1.5 s: long enough for the cancel
# below to land mid-chunk, on a slow machine or a fast one (a fixed count
# rendered in 0.07 s once the renderer got faster, and the cancelled task had
# finished its chunk before scancel ran). Calibrated on one frame's render
# time as snowfx prints it ("... at N spp in Xs").
if [[ -n "${SLURM_TEST_SPP:-}" ]]; then
    spp="$SLURM_TEST_SPP"
else
    "$snowfx" render "$scene" --frames 1 --spp 64 --progress none -o "$tmp/calibration/$pattern" \
        >"$tmp/log/calibration.log" 2>&1 || { tail -n 20 "$tmp/log/calibration.log" >&2; die "calibration render failed"; }
    t_frame="$(sed -n 's/.* at 64 spp in \([0-9.]*\)s.*/\1/p' "$tmp/log/calibration.log" | head -1)"
    [[ -n "$t_frame" ]] || die "calibration render: no 'at 64 spp in Xs' line in $tmp/log/calibration.log"
    spp="$(echo "t = $t_frame; if (t < 0.001) t = 0.001; s = 64 * 1.5 / t; if (s < 64) s = 64; if (s > 100000) s = 100000; scale = 0; s / 1" | bc)"
    log "one frame at 64 spp took ${t_frame} s: rendering at $spp spp (~1.5 s per frame)"
fi

log "rendering $frames locally"
t0=$(date +%s.%N)
"$snowfx" render "$scene" --frames "$frames" --spp "$spp" --progress none -o "$local_dir/$pattern" >"$tmp/log/local.log" 2>&1 ||
    { tail -n 20 "$tmp/log/local.log" >&2; die "local render failed"; }
t_local=$(echo "$(date +%s.%N) - $t0" | bc)

t0=$(date +%s.%N)
submit() {
    "$snowfx" farm submit "$scene" --frames "$frames" --chunk "$chunk" --partition snowfx \
        --spp "$spp" --log-dir "$tmp/log" -o "$farm_dir/$pattern"
}
job="$(submit)" || die "snowfx farm submit failed"
[[ "$job" =~ ^[0-9]+$ ]] || die "farm submit printed '$job', expected a job id"
log "submitted job $job"

# Cancel the second task (frames 4-6; its task id is its first frame) once
# it has written its first frame, so the kill lands in the middle of a chunk.
victim="${job}_4"
st=""
for _ in $(seq 1200); do
    st="$(scontrol show job "$victim" 2>/dev/null | grep -o 'JobState=[A-Z]*' | head -1 || true)"
    [[ -f "$farm_dir/frame.0004.exr" || "$st" == JobState=COMPLETED || "$st" == JobState=FAILED ]] && break
    sleep 0.1
done
[[ "$st" == JobState=RUNNING ]] || die "task $victim not running when its first frame appeared (state '$st')"
scancel "$victim"
log "cancelled $victim (running, frame 4 written)"
wait_job "$job"

"$snowfx" farm status "$job" --wait --timeout 600 >"$tmp/status1.txt" 2>&1 && die "farm status exits 0 for a job with a cancelled task"
cat "$tmp/status1.txt" >&2
grep -Eq 'task 4 +CANCELLED' "$tmp/status1.txt" || die "farm status does not show the cancelled task"

# No partial file under a final name: every frame present must be complete.
declare -A before
present=0
for f in "$farm_dir"/frame.[0-9][0-9][0-9][0-9].exr; do
    [[ -e "$f" ]] || continue
    present=$((present + 1))
    before["$f"]="$(stat -c %Y.%i "$f")"
done
missing=$((12 - present))
(( missing > 0 )) || die "the cancelled task had already written all its frames; nothing to resume"
partials="$(find "$farm_dir" -name '*.partial.exr' | wc -l)"
log "$missing frame(s) missing after the kill; resubmitting"

job2="$(submit)" || die "resubmission failed"
wait_job "$job2"
"$snowfx" farm status "$job2" --wait --timeout 600 >"$tmp/status2.txt" 2>&1 || { cat "$tmp/status2.txt" >&2; die "resubmitted job $job2 did not complete"; }
cat "$tmp/status2.txt" >&2
t_farm=$(echo "$(date +%s.%N) - $t0" | bc)

# ---- 4. checks ----------------------------------------------------------------
rerendered=0
for i in $(seq 1 12); do
    name="$(printf 'frame.%04d.exr' "$i")"
    f="$farm_dir/$name"
    [[ -f "$f" ]] || die "frame $i missing: $f"
    "$snowfx" stats "$f" --json >/dev/null 2>&1 || die "frame $i is not a complete EXR: $f"
    idiff -q -fail 0 -failpercent 0 -warn 0 "$local_dir/$name" "$f" >/dev/null 2>&1 ||
        die "frame $i differs from the local render"
    if [[ -n "${before[$f]:-}" ]]; then
        [[ "${before[$f]}" == "$(stat -c %Y.%i "$f")" ]] || die "frame $i existed and was rendered again"
    else
        rerendered=$((rerendered + 1))
    fi
done
leftover="$(find "$farm_dir" -type f ! -name 'frame.[0-9][0-9][0-9][0-9].exr' ! -name 'frame.[0-9][0-9][0-9][0-9].png' ! -name '*.partial.exr' | head -5)"
[[ -z "$leftover" ]] || die "temporary files left behind: $leftover"

printf 'slurm-test: PASS: 12 frames at %s spp, chunks of %d, task %s cancelled mid-chunk (%d partial frame flushed aside), %d frame(s) re-rendered on resubmit, %d kept; wall time farm %.1fs incl. resubmit (local %.1fs)\n' \
    "$spp" "$chunk" "$victim" "$partials" "$rerendered" "$((12 - rerendered))" "$t_farm" "$t_local"
