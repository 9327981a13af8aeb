#!/usr/bin/env bash
# End-to-end test of the Slurm scripts beside this file on a real single-node Slurm started here:
#   1. submit_study.sh's argument checks (exit 2);
#   2. munged, slurmctld and slurmd brought up on a slurm.conf in a temporary folder;
#   3. a 4-shard study through submit_study.sh (job array, then the merge with afterok);
#   4. the same study run locally with --jobs 2;
#   5. `omnitraj study diff LOCAL.db MERGED.db` must exit 0 (same runs and results, timings aside);
#   6. shards interrupted by SIGTERM exit 1 and the merge is cancelled; the same submission
#      again resumes them and merges a study equal to the local one;
#   7. a shard that exits 1 must fail its array task and get the merge cancelled, never run.
#
#   tools/slurm/test_slurm.sh BUILD_DIR     the program is BUILD_DIR/bin/omnitraj
#   tools/slurm/test_slurm.sh --fake        a shell stand-in for `omnitraj study` (tests Slurm only)
#   env: SLURM_TEST_TIMEOUT (1800) seconds to wait for the study's jobs, KEEP_TMP=1 keeps the
#        temporary folder (it is kept anyway when the test fails), SLURM_TEST_PORT (16817) first
#        port tried for slurmctld (slurmd takes the next free one).
# Needs root; installs slurm-wlm and munge with apt-get when missing. Exit status: 0 passed,
# 1 failed, 2 bad arguments, 77 skipped (not root, or the packages cannot be installed).
# Every daemon it starts is stopped on exit, whatever happened. Outside the temporary folder it
# writes nothing but what the packages install, and the munge key if that is missing.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { echo "usage: $0 BUILD_DIR | --fake" >&2; exit 2; }
skip() { echo "test_slurm.sh: SKIP: $*" >&2; exit 77; }
fail() { echo "test_slurm.sh: FAIL: $*" >&2; exit 1; }

(( $# == 1 )) || usage
fake=0
if [[ $1 == --fake ]]; then
  fake=1
else
  build_dir=$1
  [[ -d $build_dir ]] || { echo "test_slurm.sh: build folder '$build_dir' does not exist" >&2; exit 2; }
fi
[[ $(id -u) == 0 ]] || skip "needs root: it starts munged, slurmctld and slurmd and may apt-get install them"
if ((!fake)); then
  omnitraj=$(cd "$build_dir" && pwd)/bin/omnitraj
  [[ -x $omnitraj ]] || fail "$omnitraj is not an executable (build omnitraj first)"
  # Not just the exit status: CLI11 answers `omnitraj study --help` with the top-level help
  # (and exit 0) when there is no such subcommand.
  study_help=$("$omnitraj" study --help 2>&1) || true
  [[ $study_help == *--shard* ]] ||
    fail "$omnitraj has no 'study' subcommand with --shard ('$omnitraj study --help' does not list it)"
fi

# --- stage timing ------------------------------------------------------------------------------
# EPOCHREALTIME's decimal separator follows the locale: keep only the digits (microseconds).
now_us() { echo "${EPOCHREALTIME//[!0-9]/}"; }
t_start=$(now_us)
timings=() passed=0 stage_name="" stage_t0=0
fmt_us() { printf '%d.%d s' $(($1 / 1000000)) $(($1 / 100000 % 10)); }
stage() { stage_name=$1; stage_t0=$(now_us); echo "== $1"; }
stage_done() {
  local dt=$(($(now_us) - stage_t0))
  timings+=("$(printf '  %-44s %s' "$stage_name" "$(fmt_us "$dt")")")
  passed=$((passed + 1))
  echo "   ok ($(fmt_us "$dt"))"
  stage_name=""
}

# --- packages ----------------------------------------------------------------------------------
stage "packages (slurm-wlm, munge)"
have_tools() {
  local c
  for c in munged mungekey munge unmunge slurmctld slurmd sbatch scontrol squeue scancel sinfo; do
    command -v "$c" >/dev/null || return 1
  done
}
if ! have_tools; then
  pkgs=(slurm-wlm munge)
  # The package lists may be missing or stale on a fresh machine: update once, then retry.
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${pkgs[@]}" ||
    { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${pkgs[@]}"; } ||
    skip "could not apt-get install ${pkgs[*]}"
  have_tools || skip "${pkgs[*]} installed but a Slurm or munge command is still missing"
fi
stage_done

# --- temporary folder and cleanup ----------------------------------------------------------------
# Under /tmp rather than $TMPDIR: munge's and slurmd's Unix sockets live in it, and a socket's
# path must stay under 108 bytes.
tmp=$(mktemp -d /tmp/omnitraj-slurm.XXXXXX)
# munged runs as the munge user and must reach its folder in here; nothing in here is secret.
chmod 0711 "$tmp"
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"
chown munge:munge "$tmp/munge"
chmod 0711 "$tmp/munge"  # munged insists that every client can traverse its socket's folder
munge_socket=$tmp/munge/munge.socket
munged_pid="" slurmctld_pid="" slurmd_pid=""
export SLURM_CONF=$tmp/slurm.conf

# Stops a daemon that is a child of this shell: SIGTERM, up to 20 s, then SIGKILL. A child that
# has exited stays a zombie until reaped, so "gone" means no /proc entry or state Z.
stop_child() {
  local name=$1 pid=$2 i state
  [[ -n $pid ]] || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 200; i++)); do
    [[ -e /proc/$pid ]] || break
    read -r _ _ state _ <"/proc/$pid/stat" 2>/dev/null || break
    [[ $state == Z ]] && break
    sleep 0.1
  done
  if [[ -e /proc/$pid && $state != Z ]]; then
    echo "test_slurm.sh: $name ($pid) ignored SIGTERM for 20 s: SIGKILL" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}

# Last resort after the daemons are stopped: a process whose environment holds this test's
# SLURM_CONF (a job's shell or program, a slurmstepd, a daemon) was started by this test, since
# the variable is exported before anything starts: kill it by its id. Builtins only, no forks.
sweep() {
  local p pid vars v marker="SLURM_CONF=$SLURM_CONF"
  for p in /proc/[0-9]*; do
    pid=${p#/proc/}
    [[ $pid == "$$" ]] && continue
    mapfile -d '' vars 2>/dev/null <"$p/environ" || continue
    for v in "${vars[@]}"; do
      if [[ $v == "$marker" ]]; then
        echo "test_slurm.sh: killing leftover process $pid ($(<"$p/comm"))" >&2
        kill -KILL "$pid" 2>/dev/null || true
        break
      fi
    done
  done
}

show_logs() {
  local f
  for f in "$tmp"/*.parts/logs/*.out; do
    [[ -f $f ]] || continue
    echo "---- $f" >&2
    tail -n 100 "$f" >&2
  done
  # With -D/-F the daemons log to stderr too: show a .stderr only where there is no .log.
  for f in "$tmp"/log/munged.stderr "$tmp"/log/slurmctld.log "$tmp"/log/slurmd.log; do
    [[ -s $f ]] || f=${f%.log}.stderr
    [[ -s $f ]] || continue
    echo "---- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

cleanup() {
  local rc=$? t0 i
  set +e  # best effort from here on: every step runs even if one fails
  trap - INT TERM
  cd /
  [[ -n $stage_name ]] && echo "   FAILED in stage: $stage_name (exit $rc)" >&2
  t0=$(now_us)
  if [[ -n $slurmctld_pid && -e /proc/$slurmctld_pid ]]; then
    # Cancel what is left first (KillWait=2), so slurmd can clean its steps up before it stops.
    # Every job of this private cluster is this test's.
    if [[ -n $(squeue -h -o %A 2>/dev/null | head -1) ]]; then
      scancel --user=root 2>/dev/null
      for ((i = 0; i < 30; i++)); do
        [[ -z $(squeue -h -o %A 2>/dev/null | head -1) ]] && break
        sleep 1
      done
    fi
  fi
  stop_child slurmd "$slurmd_pid"
  stop_child slurmctld "$slurmctld_pid"
  stop_child munged "$munged_pid"
  sweep
  timings+=("$(printf '  %-44s %s' "teardown" "$(fmt_us $(($(now_us) - t0)))")")
  if ((rc != 0 && rc != 77)); then
    show_logs
  fi
  echo "stage times:"
  printf '%s\n' "${timings[@]}"
  echo "  total                                        $(fmt_us $(($(now_us) - t_start)))"
  if ((rc == 0)) && [[ ${KEEP_TMP:-0} != 1 ]]; then
    rm -rf "$tmp"
  else
    echo "test_slurm.sh: kept $tmp"
  fi
  if ((rc == 0)); then
    echo "test_slurm: $passed passed, 0 failed"
  elif ((rc != 77)); then
    echo "test_slurm: $passed passed, 1 failed"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT   # so that cleanup runs on ^C and on kill
trap 'exit 143' TERM

# --- the program ---------------------------------------------------------------------------------
if ((fake)); then
  omnitraj=$tmp/fake-omnitraj
  # Mimics the CLI of `omnitraj study` closely enough to test the Slurm mechanics: a "database" is
  # a text file of one line per run (16 runs), shard I/N holds the runs k with k % N == I - 1,
  # a rerun skips the runs already in its database, the merge concatenates (refusing
  # duplicates) and diff compares the sorted lines.
  cat >"$omnitraj" <<'FAKE'
#!/usr/bin/env bash
set -euo pipefail
[[ ${1:-} == study ]] || { echo "fake-omnitraj: only 'study' is faked" >&2; exit 2; }
shift
case ${1:-} in
  --help) echo "fake omnitraj study STUDY --db DB [--shard I/N] [--jobs J] | merge | diff"; exit 0 ;;
  merge)
    out=$2; shift 2
    (( $# > 0 )) || { echo "fake-omnitraj: nothing to merge" >&2; exit 2; }
    sort "$@" >"$out.tmp"
    dups=$(cut -d' ' -f2 "$out.tmp" | uniq -d)
    [[ -z $dups ]] || { echo "fake-omnitraj: runs in two shards: $dups" >&2; exit 2; }
    mv "$out.tmp" "$out"; exit 0 ;;
  diff)
    [[ -r $2 && -r $3 ]] || exit 2
    if cmp -s <(sort "$2") <(sort "$3"); then exit 0; fi
    diff <(sort "$2") <(sort "$3") >&2 || true; exit 1 ;;
esac
study=$1; shift
db="" shard=1/1 jobs=1
while (( $# )); do
  case $1 in
    --db) db=$2 ;; --shard) shard=$2 ;; --jobs) jobs=$2 ;;
    *) echo "fake-omnitraj: unknown option $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ -r $study && -n $db && $shard =~ ^[1-9][0-9]*/[1-9][0-9]*$ && $jobs =~ ^[1-9][0-9]*$ ]] ||
  { echo "fake-omnitraj: bad input" >&2; exit 2; }
i=${shard%/*} n=${shard#*/}
(( i <= n )) || exit 2
sum=$(cksum <"$study" | cut -d' ' -f1)
# Like the real one: finished runs in the database are skipped (resume), a run takes a while,
# and SIGTERM stops after the current run with exit 1.
stop=0
trap 'stop=1' TERM INT
touch "$db"
todo=()
for ((k = 0; k < 16; k++)); do
  if (( k % n == i - 1 )) && ! grep -q "^run $(printf %02d "$k") " "$db"; then todo+=("$k"); fi
done
done_=0
for k in "${todo[@]}"; do
  (( stop )) && break
  sleep 0.25
  printf 'run %02d result %d\n' "$k" $(( (sum + k * 7919) % 100003 )) >>"$db"
  done_=$((done_ + 1))
  echo "[$done_/${#todo[@]}] run $k: verified (0.25 s)" >&2
done
if (( done_ < ${#todo[@]} )); then echo "fake-omnitraj: shard $shard INTERRUPTED, rerun to resume"; exit 1; fi
echo "fake-omnitraj: shard $shard complete, $(wc -l <"$db") runs, jobs $jobs"
FAKE
  chmod 0755 "$omnitraj"
fi

study=$tmp/study.json
cat >"$study" <<'JSON'
{
  "format": "omnitraj-study/1",
  "name": "slurm-test",
  "problems": [ {"suite": "slot,floor_hole", "seed": 3, "count": 4} ],
  "variants": { "solvers": ["lbfgs"], "attitude_maps": ["stereographic", "lie_algebra"] },
  "repeats": 1,
  "time_limit": 120
}
JSON
# For the interruption: the same with more problems, so that each shard (40 runs, about 4 s
# here) is still running when it is signalled after its first run.
resume_study=$tmp/resume.json
sed 's/"count": 4}/"count": 80}/; s/"slurm-test"/"slurm-resume"/' "$study" >"$resume_study"
grep -q '"count": 80}' "$resume_study" || fail "could not write $resume_study"
shards=4

# --- submit_study.sh's argument checks (no Slurm needed) -----------------------------------------
stage "submit_study.sh argument checks"
expect_2() {
  local what=$1 rc=0
  shift
  OMNITRAJ=$omnitraj "$here/submit_study.sh" "$@" >/dev/null 2>"$tmp/log/args.err" || rc=$?
  ((rc == 2)) || fail "submit_study.sh with $what: exit $rc, expected 2"
  [[ -s $tmp/log/args.err ]] || fail "submit_study.sh with $what: exit 2 without a message"
}
expect_2 "no arguments"
expect_2 "two arguments" "$study" 4
expect_2 "a missing study file" "$tmp/nonexistent.json" 4 "$tmp/x.db"
expect_2 "SHARDS=0" "$study" 0 "$tmp/x.db"
expect_2 "SHARDS=abc" "$study" abc "$tmp/x.db"
expect_2 "a missing output folder" "$study" 4 "$tmp/nonexistent/x.db"
rc=0; OMNITRAJ=$tmp/nonexistent "$here/submit_study.sh" "$study" 4 "$tmp/x.db" >/dev/null 2>&1 || rc=$?
((rc == 2)) || fail "submit_study.sh with a missing OMNITRAJ: exit $rc, expected 2"
stage_done

# --- Slurm bring-up ------------------------------------------------------------------------------
stage "bring-up (munged, slurmctld, slurmd)"
# Debian's munge package creates /etc/munge/munge.key when it installs; it is created here only
# when missing (removed by hand since), and then left in place like the package's own.
if [[ ! -f /etc/munge/munge.key ]]; then
  setpriv --reuid=munge --regid=munge --init-groups mungekey -c -k /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
fi
# Socket, pid and seed in the temporary folder: the system's munged (if any) is untouched.
# -F (foreground, logging to stderr) makes it a child of this shell with a known pid; setpriv
# execs it as the munge user, where runuser would stay in between as its parent.
setpriv --reuid=munge --regid=munge --init-groups \
  munged -F --socket="$munge_socket" --pid-file="$tmp/munge/munged.pid" \
  --seed-file="$tmp/munge/munged.seed" \
  >"$tmp/log/munged.stderr" 2>&1 &
munged_pid=$!
for ((i = 0; i < 100; i++)); do
  [[ -S $munge_socket ]] && break
  [[ -e /proc/$munged_pid ]] || fail "munged exited at start"
  sleep 0.1
done
munge -n -S "$munge_socket" | unmunge -S "$munge_socket" >/dev/null ||
  fail "munge credential round trip through $munge_socket failed"

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=${SLURM_TEST_PORT:-16817}
while ! port_free "$ctld_port"; do ctld_port=$((ctld_port + 1)); done
slurmd_port=$((ctld_port + 1))
while ! port_free "$slurmd_port"; do slurmd_port=$((slurmd_port + 1)); done

host=$(hostname -s)
# The node as slurmd sees it (CPUs, sockets, cores, threads, RealMemory): a node configured with
# more than it has is drained at registration.
# Not `slurmd -C | head -n 1`: head closing early could fail the pipe under pipefail.
node_line=$(slurmd -C) || fail "'slurmd -C' failed"
node_line=${node_line%%$'\n'*}
[[ $node_line == "NodeName=$host "* ]] || fail "unexpected 'slurmd -C' output: $node_line"
cat >"$SLURM_CONF" <<CONF
# Single-node test cluster of tools/slurm/test_slurm.sh; every path under $tmp.
ClusterName=omnitrajtest
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
# No cgroups: they need a writable cgroup hierarchy and systemd, neither of which test machines have.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/state/slurmctld.pid
SlurmdPidFile=$tmp/spool/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
ReturnToService=2
# Keep finished jobs visible to 'scontrol show job' for the whole test (there is no slurmdbd).
MinJobAge=3600
KillWait=2
SchedulerParameters=sched_interval=1
$node_line State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
# -D: in the foreground, as children of this shell, so their pids are known at once.
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.stderr" 2>&1 &
slurmctld_pid=$!
slurmd -D -f "$SLURM_CONF" >"$tmp/log/slurmd.stderr" 2>&1 &
slurmd_pid=$!
node_state=""
for ((i = 0; i < 120; i++)); do
  [[ -e /proc/$slurmctld_pid ]] || fail "slurmctld exited at start"
  [[ -e /proc/$slurmd_pid ]] || fail "slurmd exited at start"
  node_state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [[ $node_state == idle ]] && break
  sleep 0.25
done
[[ $node_state == idle ]] ||
  fail "node $host not idle after 60 s (state '$node_state'): $(scontrol show node "$host" 2>&1)"
stage_done

# --- jobs ----------------------------------------------------------------------------------------
# The distinct states of a job (every task of an array), e.g. "COMPLETED FAILED".
# Empty for an unknown job. (Command substitutions in assignments below end in `|| true` where
# the command may fail: under set -e a failing one would end the test without a word.)
job_states() {
  local info
  info=$(scontrol show job -o "$1" 2>/dev/null) || true
  grep -o 'JobState=[A-Z_]*' <<<"$info" | cut -d= -f2 | sort -u | xargs || true
}
# Waits until every task of job $1 is in a final state, at most $2 seconds.
wait_job() {
  local id=$1 timeout=$2 t0=$SECONDS states s running
  while :; do
    states=$(job_states "$id")
    [[ -n $states ]] || fail "job $id is unknown to slurmctld"
    running=0
    for s in $states; do
      case $s in
        COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | PREEMPTED | BOOT_FAIL | DEADLINE | OUT_OF_MEMORY) ;;
        *) running=1 ;;
      esac
    done
    ((running)) || return 0
    ((SECONDS - t0 < timeout)) ||
      fail "job $id not finished after $timeout s (states: $states): $(scontrol show job "$id" 2>&1)"
    sleep 0.5
  done
}
# submit PROGRAM STUDY OUT.db: submits through submit_study.sh; sets array_job and merge_job.
submit() {
  local out
  out=$(OMNITRAJ=$1 "$here/submit_study.sh" "$2" "$shards" "$3" \
    --chdir="$tmp/work" --cpus-per-task=1 --time=30) || fail "submit_study.sh failed"
  array_job=$(sed -n 's/^array_job=//p' <<<"$out")
  merge_job=$(sed -n 's/^merge_job=//p' <<<"$out")
  [[ $array_job =~ ^[0-9]+$ && $merge_job =~ ^[0-9]+$ ]] || fail "submit_study.sh printed no job ids: $out"
  echo "   array job $array_job, merge job $merge_job"
}

stage "sharded study on Slurm ($shards shards + merge)"
merged=$tmp/merged.db
submit "$omnitraj" "$study" "$merged"
timeout=${SLURM_TEST_TIMEOUT:-1800}
wait_job "$merge_job" "$timeout"
wait_job "$array_job" 60
[[ $(job_states "$array_job") == COMPLETED ]] ||
  fail "shard array $array_job ended as: $(job_states "$array_job")"
[[ $(job_states "$merge_job") == COMPLETED ]] ||
  fail "merge job $merge_job ended as: $(job_states "$merge_job")"
for ((i = 1; i <= shards; i++)); do
  [[ -s $tmp/merged.parts/shard-$i.db ]] || fail "shard $i wrote no database"
done
[[ -s $merged ]] || fail "the merge job wrote no $merged"
stage_done

stage "same study locally (--jobs 2)"
local_db=$tmp/local.db
rc=0
"$omnitraj" study "$study" --db "$local_db" --jobs 2 >"$tmp/log/local.out" 2>&1 || rc=$?
((rc == 0)) || { tail -n 50 "$tmp/log/local.out" >&2; fail "local study exited $rc"; }
stage_done

stage "omnitraj study diff LOCAL MERGED"
rc=0
"$omnitraj" study diff "$local_db" "$merged" >"$tmp/log/diff.out" 2>&1 || rc=$?
cat "$tmp/log/diff.out"
((rc == 0)) || fail "the merged study differs from the local one (diff exit $rc)"
stage_done

# --- interrupted shards resume -------------------------------------------------------------------
stage "interrupted shards resume"
resumed=$tmp/resumed.db
submit "$omnitraj" "$resume_study" "$resumed"
# One SIGTERM to the program of each running task that has recorded a run (it installs its
# SIGTERM handler just before its first run; a signal before that would kill it instead), as
# --signal=B:TERM@60 does before a time limit. By pid (`scontrol listpids`, this node) rather
# than `scancel --batch --signal=TERM`: for array tasks Slurm 22.05 delivers that signal, then
# answers "Job can not be altered now, try again later", and scancel sends it again 5 s later,
# and a second SIGTERM ends omnitraj at once instead of letting it stop cleanly.
running=""
for ((i = 0; i < 3000; i++)); do
  while read -r j task; do
    grep -qs '^\[ *1/' "$tmp/resumed.parts/logs/study-${array_job}_$task.out" || continue
    pid=$(scontrol listpids "$j" 2>/dev/null | awk '$3 == "batch" && $4 == "0" { print $1 }') || true
    [[ -n $pid ]] && kill -TERM "$pid" 2>/dev/null && running+=" ${array_job}_$task"
  done < <(squeue -h -j "$array_job" -t RUNNING -o '%A %K')
  [[ -n $running ]] && break
  sleep 0.1
done
[[ -n $running ]] || fail "no task of array $array_job recorded a run while running, within 300 s"
echo "   SIGTERM to the program of task(s)$running"
wait_job "$array_job" "$timeout"
wait_job "$merge_job" 120
for t in $running; do
  # Not `scontrol | grep -q`: grep quitting early fails the pipe (SIGPIPE) under pipefail.
  info=$(scontrol show job -o "$t" 2>&1) || true
  [[ $info == *"JobState=FAILED "*"ExitCode=1:0"* ]] || fail "interrupted task $t did not exit 1: $info"
done
[[ $(job_states "$merge_job") == CANCELLED ]] ||
  fail "merge $merge_job ended as '$(job_states "$merge_job")' after interrupted shards, expected CANCELLED"
[[ ! -e $resumed ]] || fail "the merge ran although shards were interrupted"
echo "   interrupted:$running; submitting the same study again"
submit "$omnitraj" "$resume_study" "$resumed"
wait_job "$merge_job" "$timeout"
[[ $(job_states "$array_job") == COMPLETED && $(job_states "$merge_job") == COMPLETED ]] ||
  fail "resumed study: array $(job_states "$array_job"), merge $(job_states "$merge_job")"
resume_local=$tmp/resume-local.db
rc=0
"$omnitraj" study "$resume_study" --db "$resume_local" --jobs 2 >"$tmp/log/resume-local.out" 2>&1 || rc=$?
((rc == 0)) || { tail -n 50 "$tmp/log/resume-local.out" >&2; fail "local run of $resume_study exited $rc"; }
rc=0
"$omnitraj" study diff "$resume_local" "$resumed" >"$tmp/log/diff-resumed.out" 2>&1 || rc=$?
cat "$tmp/log/diff-resumed.out"
((rc == 0)) || { cat "$tmp/log/diff-resumed.out" >&2; fail "the resumed study differs from the local one (exit $rc)"; }
stage_done

# --- a failing shard -----------------------------------------------------------------------------
stage "failed shard cancels the merge"
# Shard 2 exits 1 ("incomplete"); the others write an empty shard at once. The merge must be
# cancelled by Slurm (afterok never satisfied, --kill-on-invalid-dep) and never run.
failing=$tmp/failing-omnitraj
cat >"$failing" <<'FAIL'
#!/usr/bin/env bash
set -euo pipefail
db="" shard=""
while (( $# )); do
  case $1 in --db) db=$2; shift ;; --shard) shard=$2; shift ;; esac
  shift
done
if [[ $shard == 2/* ]]; then echo "failing-omnitraj: shard 2 exits 1 on purpose" >&2; exit 1; fi
: >"$db"
FAIL
chmod 0755 "$failing"
submit "$failing" "$study" "$tmp/failing.db"
wait_job "$array_job" 120
wait_job "$merge_job" 120
[[ $(job_states "$array_job") == "COMPLETED FAILED" ]] ||
  fail "array $array_job ended as '$(job_states "$array_job")', expected COMPLETED and FAILED"
info=$(scontrol show job -o "${array_job}_2" 2>&1) || true
[[ $info == *"JobState=FAILED "*"ExitCode=1:0"* ]] || fail "shard 2 did not fail with exit code 1: $info"
[[ $(job_states "$merge_job") == CANCELLED ]] ||
  fail "merge $merge_job ended as '$(job_states "$merge_job")', expected CANCELLED"
[[ ! -e $tmp/failing.db ]] || fail "the merge ran although a shard failed"
stage_done

echo "test_slurm.sh: all stages passed ($( ((fake)) && echo "fake omnitraj" || echo "$omnitraj"))"
