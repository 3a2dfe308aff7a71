#!/usr/bin/env bash
# The tree's Slurm job scripts under a real Slurm (issue 22): a one-node cluster from Debian's
# packages (munge, slurmctld, slurmd, slurm-client; scripts/fibreperm.sh test installs them),
# started without systemd in a temporary directory as root, runs
#   jobs/slurm/single.sbatch  (2 tasks, the permeability scene): its summary.json must parse and
#       hold the scene's keys, 2 ranks, convergence, and K equal to a direct mpirun run of the same
#       input (to round-off); log_view.txt must be there;
#   jobs/slurm/single.sbatch  with a bad option: the run fails and must leave no output directory;
#   jobs/slurm/scaling.sbatch (2 tasks, RANKS=1,2, SCENES=permeability): its CSV must have the
#       strong and weak rows at 1 and 2 ranks, the balance CSV rows at 2 ranks (the default 3,4
#       capped to the allocation), and no temporary directory or lock may be left behind.
# Judged by the jobs' output files only, never by the job state (a job whose step never started
# can still be reported COMPLETED with exit 0). The jobs are submitted from a directory where
# build/fibreperm, input/ and jobs/ are links to $FIBREPERM_EXE and the source tree's input/ and
# jobs/, so the tree's scripts run the executable under test.
# Environment: FIBREPERM_EXE, FIBREPERM_SOURCE_DIR (ctest's FIBREPERM_TEST_ENV);
#   FIBREPERM_SKIP_SLURM=1 skips the test (exit 77); FIBREPERM_SLURM_TIMEOUT (s, default 120) is
#   the wait for all jobs; FIBREPERM_SLURM_KEEP=1 keeps the temporary directory.
# Fails (not skips) without the Slurm binaries or without root: the README's test command
# (scripts/fibreperm.sh test) installs them and runs as root. Every wait is bounded (about 250 s
# at worst, under the ctest TIMEOUT of 300 s), and the daemons are stopped by their PIDs on exit.
set -euo pipefail

die() { echo "slurm_cluster: FAIL: $*" >&2; exit 1; }
say() { echo "slurm_cluster: $*"; }

if [ "${FIBREPERM_SKIP_SLURM:-0}" = 1 ]; then
  say "skipped (FIBREPERM_SKIP_SLURM=1)"
  exit 77
fi
: "${FIBREPERM_EXE:?set FIBREPERM_EXE to the fibreperm executable (ctest sets it)}"
: "${FIBREPERM_SOURCE_DIR:?set FIBREPERM_SOURCE_DIR to the source tree (ctest sets it)}"
EXE=$(readlink -f "$FIBREPERM_EXE")
SRC=$(readlink -f "$FIBREPERM_SOURCE_DIR")
[ -x "$EXE" ] || die "no executable at FIBREPERM_EXE=$FIBREPERM_EXE"
missing=()
for b in munged mungekey munge unmunge slurmctld slurmd sbatch squeue scontrol scancel sinfo mpirun python3; do
  command -v "$b" >/dev/null 2>&1 || missing+=("$b")
done
[ ${#missing[@]} -eq 0 ] || die "missing ${missing[*]}: run scripts/fibreperm.sh test, which installs" \
  "slurmctld slurmd slurm-client munge (or set FIBREPERM_SKIP_SLURM=1 to skip this test)"
[ "$(id -u)" -eq 0 ] || die "needs root (munged, slurmd and SlurmUser=root; scripts/fibreperm.sh test runs as root)" \
  "(or set FIBREPERM_SKIP_SLURM=1 to skip this test)"

T0=$(date +%s)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fibreperm-slurm.XXXXXX")
PIDS=()       # daemons, stopped in reverse order
JOBS=()
ok=0
show_logs() {
  for f in "$TMP"/log/slurmctld.log "$TMP"/log/slurmd.log "$TMP"/log/munged.log "$TMP"/log/*.stdout "$TMP"/submit/*.out; do
    [ -s "$f" ] || continue
    echo "----- $f (last 60 lines)"
    tail -n 60 "$f"
  done
}
cleanup() {
  rc=$?
  set +e
  if [ ${#JOBS[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ]; then
    scancel "${JOBS[@]}" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  [ "$ok" = 1 ] || show_logs
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    p=${PIDS[$i]}
    kill -TERM "$p" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  if [ "${FIBREPERM_SLURM_KEEP:-0}" = 1 ]; then say "kept $TMP"; else rm -rf "$TMP"; fi
  [ "$ok" = 1 ] && say "passed in $(($(date +%s) - T0)) s"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# Waits up to $1 s for the command "${@:2}" to succeed.
wait_for() {
  local t=$1; shift
  local end=$(($(date +%s) + t))
  until "$@" >/dev/null 2>&1; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.2
  done
}
alive() { kill -0 "$1" 2>/dev/null || die "$2 exited at start-up (log above)"; }

mkdir -p "$TMP"/{munge,log,state,spool,jobtmp,submit/build,direct}
chmod 700 "$TMP/munge"

# munge: a key of our own, its socket, pid, seed and log in the temporary directory.
MSOCK=$TMP/munge/munge.socket.2
mungekey --create --keyfile "$TMP/munge/munge.key" 2>"$TMP/log/mungekey.stdout" \
  || dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1 count=1024 status=none
chmod 600 "$TMP/munge/munge.key"
munged --foreground --force --key-file "$TMP/munge/munge.key" --socket "$MSOCK" \
  --pid-file "$TMP/munge/munged.pid" --seed-file "$TMP/munge/munged.seed" --log-file "$TMP/log/munged.log" \
  >"$TMP/log/munged.stdout" 2>&1 &
PIDS+=($!)
munge_ok() { munge -n -S "$MSOCK" | unmunge -S "$MSOCK"; }
wait_for 20 munge_ok || { alive "${PIDS[-1]}" munged; die "munged did not answer on $MSOCK within 20 s"; }

# Two free TCP ports on the loopback for slurmctld and slurmd (another cluster may be running).
read -r PCTLD PSLURMD < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

NCPU=$(nproc)
# The jobs inherit this environment (sbatch --export=ALL). Under srun, Open MPI does not know that
# the 2 cores are shared with other work and busy-polls: the 2-rank runs took 10-20 x longer at
# load 4 (scaling job 36 s instead of 10 s). Yielding when idle changes the timing only.
export OMPI_MCA_mpi_yield_when_idle=${OMPI_MCA_mpi_yield_when_idle:-1}
export SLURM_CONF=$TMP/slurm.conf
: >"$TMP/plugstack.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=fibreperm-test
# Job ids (and so the scripts' /tmp/fibreperm-timing-<jobid>.lock) apart from another such cluster's.
FirstJobId=$(( (RANDOM % 30000 + 1) * 1000 ))
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$PCTLD
SlurmdPort=$PSLURMD
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MSOCK
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$TMP/plugstack.conf
# Debian's Open MPI supports only PMIx (the scripts also pass --mpi explicitly).
MpiDefault=pmix
# With the cgroup default the batch step never starts (no cgroup freezer here), yet Slurm records
# the job as completed with exit 0 (and drains the node).
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# A job larger than the partition is refused at submission instead of pending forever.
EnforcePartLimits=ALL
ReturnToService=2
MailProg=/bin/true
KillWait=5
MinJobAge=600
NodeName=localhost NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$NCPU State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=10 State=UP
EOF

slurmctld -D -f "$SLURM_CONF" >"$TMP/log/slurmctld.stdout" 2>&1 &
PIDS+=($!)
ctld_up() { scontrol ping | grep -q UP; }
wait_for 30 ctld_up || { alive "${PIDS[-1]}" slurmctld; die "slurmctld not up within 30 s"; }
slurmd -D -N localhost -f "$SLURM_CONF" >"$TMP/log/slurmd.stdout" 2>&1 &
PIDS+=($!)
node_idle() { sinfo -h -n localhost -o %T | grep -q '^idle'; }
wait_for 30 node_idle || { alive "${PIDS[-1]}" slurmd; die "node localhost not idle within 30 s: $(sinfo -h -o '%T %E' 2>&1)"; }
say "cluster up: $NCPU CPUs, slurmctld :$PCTLD, slurmd :$PSLURMD, $(($(date +%s) - T0)) s"

# The submit directory: the tree's jobs/ and input/, the executable under test as build/fibreperm.
SUB=$TMP/submit
ln -s "$EXE" "$SUB/build/fibreperm"
ln -s "$SRC/input" "$SUB/input"
ln -s "$SRC/jobs" "$SUB/jobs"
cd "$SUB"
submit() {  # submit ENV... -- SBATCH-ARGS...: prints the job id
  local envs=()
  while [ "$1" != -- ]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" timeout 30 sbatch --parsable --time=5 "$@" | cut -d';' -f1
}
J1=$(submit -- --ntasks=2 jobs/slurm/single.sbatch) || die "sbatch single.sbatch refused"
JOBS+=("$J1")
J2=$(submit EXTRA="-fibre_porosity 7" -- --ntasks=2 jobs/slurm/single.sbatch) || die "sbatch (bad option) refused"
JOBS+=("$J2")
J3=$(submit RANKS=1,2 SCENES=permeability TMPDIR="$TMP/jobtmp" -- --ntasks=2 jobs/slurm/scaling.sbatch) \
  || die "sbatch scaling.sbatch refused"
JOBS+=("$J3")
say "submitted single $J1, single with a bad option $J2, scaling $J3"

# Meanwhile, the reference: the same input run directly with mpirun on 2 ranks.
timeout 120 mpirun --oversubscribe -n 2 "$EXE" -options_file "$SRC/input/permeability.opts" -output_dir "$TMP/direct" \
  >"$TMP/log/direct.stdout" 2>&1 || die "direct mpirun run failed: $(tail -5 "$TMP/log/direct.stdout")"

# Wait for the jobs to leave the queue (their state is printed, not judged).
end=$(($(date +%s) + ${FIBREPERM_SLURM_TIMEOUT:-120}))
while [ -n "$(squeue -h -o %i 2>/dev/null)" ]; do
  [ "$(date +%s)" -lt "$end" ] || { squeue; sinfo -R; die "jobs still queued or running after ${FIBREPERM_SLURM_TIMEOUT:-120} s"; }
  sleep 1
done
for j in "${JOBS[@]}"; do
  say "job $j: $(scontrol show job "$j" -o 2>/dev/null | grep -oE '(JobState|ExitCode)=[^ ]+' | tr '\n' ' ')(not judged)"
done

# single.sbatch: summary.json of the permeability scene on 2 ranks, K as the direct run's.
python3 - "$SUB/output/permeability-$J1" "$TMP/direct/summary.json" <<'EOF' || die "single.sbatch (job $J1): wrong output (above)"
import json, os, sys
out, ref = sys.argv[1], sys.argv[2]
f = os.path.join(out, "summary.json")
if not os.path.isfile(f):
    sys.exit(f"no {f}")
s, r = json.load(open(f)), json.load(open(ref))
for k in ("scene", "ranks", "converged", "grid", "permeability_m2", "dimensionless_permeability", "porosity"):
    if k not in s:
        sys.exit(f"{f}: no key {k!r}")
bad = [f"{k} = {s[k]!r}, expected {v!r}" for k, v in
       (("scene", "permeability"), ("ranks", 2), ("converged", True), ("grid", r["grid"]), ("porosity", r["porosity"]))
       if s[k] != v]
for k in ("permeability_m2", "dimensionless_permeability"):
    if not abs(s[k] - r[k]) <= 1e-9 * abs(r[k]):
        bad.append(f"{k} = {s[k]!r}, the direct mpirun run gives {r[k]!r}")
if not os.path.isfile(os.path.join(out, "log_view.txt")) or \
        "Summary of Stages" not in open(os.path.join(out, "log_view.txt")).read():
    bad.append("no PETSc -log_view in log_view.txt")
if bad:
    sys.exit(f"{f}: " + "; ".join(bad))
print(f"slurm_cluster: single.sbatch: K = {s['permeability_m2']!r} m^2, K/d^2 = {s['dimensionless_permeability']!r} "
      f"(direct run {r['permeability_m2']!r}), 2 ranks, converged")
EOF

# single.sbatch with a bad option: fibreperm's error in the job's output, no output directory.
grep -q "fibre_porosity" "$SUB/fibreperm-$J2.out" 2>/dev/null \
  || die "single.sbatch with a bad option (job $J2): fibreperm's error not in fibreperm-$J2.out"
[ ! -e "$SUB/output/permeability-$J2" ] \
  || die "single.sbatch with a bad option (job $J2) left output/permeability-$J2 behind"
say "single.sbatch with a bad option: failed with fibreperm's error, no output directory left"

# scaling.sbatch: rows for the ranks asked, balance at 2 ranks, no temporary files or lock left.
python3 - "$SUB/output/scaling-$J3" <<'EOF' || die "scaling.sbatch (job $J3): wrong output (above)"
import csv, os, sys
out = sys.argv[1]
for suffix in (".csv", "_balance.csv", "_tables.md"):
    if not os.path.isfile(out + suffix):
        sys.exit(f"no {out + suffix}")
rows = list(csv.DictReader(open(out + ".csv")))
got = sorted((r["scene"], r["study"], int(r["ranks"]), r["kind"]) for r in rows)
want = sorted(("permeability", st, P, "timing") for st in ("strong", "weak") for P in (1, 2))
if got != want:
    sys.exit(f"{out}.csv: rows {got}, expected {want}")
for r in rows:
    if not float(r["wall_s"]) > 0:
        sys.exit(f"{out}.csv: wall_s {r['wall_s']} in {r}")
    if r["study"] == "strong" and not float(r["answer_rel_diff_vs_1"]) < 1e-8:
        sys.exit(f"{out}.csv: strong {r['ranks']} ranks: K differs from 1 rank by {r['answer_rel_diff_vs_1']}")
b = list(csv.DictReader(open(out + "_balance.csv")))
if sorted((r["ranks"], r["balance"]) for r in b) != sorted([("2", "none"), ("2", "particles"), ("2", "particles")]):
    sys.exit(f"{out}_balance.csv: rows {[(r['ranks'], r['balance']) for r in b]}, expected the 3 balance runs at 2 ranks")
print(f"slurm_cluster: scaling.sbatch: {len(rows)} rows (strong, weak at 1 and 2 ranks), {len(b)} balance rows at 2 ranks")
EOF
grep -q "balance study at 2 ranks instead of 3,4" "$SUB/scaling-$J3.out" \
  || die "scaling.sbatch (job $J3): no message that the balance study was capped to 2 ranks"
left=$(find "$TMP/jobtmp" -mindepth 1 -maxdepth 1 -name 'fibreperm-scaling-*')
[ -z "$left" ] || die "scaling.sbatch (job $J3) left temporary directories: $left"
[ ! -e "/tmp/fibreperm-timing-$J3.lock" ] || die "scaling.sbatch (job $J3) left /tmp/fibreperm-timing-$J3.lock"
say "scaling.sbatch: no temporary directory or lock left"
ok=1
