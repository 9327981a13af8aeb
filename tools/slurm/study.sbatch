#!/usr/bin/env bash
# One shard of an `omnitraj study` per task of a Slurm job array (shard = array index, 1-based):
#
#   OMNITRAJ=/path/to/omnitraj STUDY=/abs/study.json PARTS=/abs/parts SHARDS=N \
#     sbatch --array=1-N --export=ALL,OMNITRAJ,STUDY,PARTS,SHARDS tools/slurm/study.sbatch
#
# (tools/slurm/submit_study.sh does this and queues the merge after it.) Each task writes
# $PARTS/shard-<index>.db with `--jobs` = the task's CPUs (--cpus-per-task, default 1).
# The task's exit status is the program's: 0 shard complete, 1 interrupted or incomplete,
# 2 bad input; anything but 0 keeps the merge (queued with afterok) from running.
#SBATCH --job-name=omnitraj-study
# SIGTERM to the program (B: the batch shell, which exec below makes the program) 60 s before
# the time limit: it kills the runs in flight (made again on resume), keeps what is finished
# and exits 1, instead of being killed KillWait seconds after the limit. Rerunning resumes.
#SBATCH --signal=B:TERM@60
set -euo pipefail

fail() { echo "study.sbatch: $*" >&2; exit 2; }
# Checked here too, since the script can be submitted by hand: an unset variable would otherwise
# surface as an obscure error from the program, or as a shard written to the wrong place.
[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || fail "not an array task: submit with --array=1-SHARDS"
[[ -n ${STUDY:-} ]] || fail "STUDY (the study file) is not set: pass it with --export"
[[ -n ${PARTS:-} ]] || fail "PARTS (the folder for the shard databases) is not set: pass it with --export"
[[ ${SHARDS:-} =~ ^[1-9][0-9]*$ ]] || fail "SHARDS must be a positive integer, got '${SHARDS:-}'"
(( SLURM_ARRAY_TASK_ID >= 1 && SLURM_ARRAY_TASK_ID <= SHARDS )) ||
  fail "array index $SLURM_ARRAY_TASK_ID is outside 1-$SHARDS (shards are 1-based: --array=1-$SHARDS)"
[[ -r $STUDY ]] || fail "study file $STUDY is missing or unreadable on $(hostname -s)"
OMNITRAJ=${OMNITRAJ:-omnitraj}
command -v "$OMNITRAJ" >/dev/null || fail "program '$OMNITRAJ' not found on $(hostname -s) (set OMNITRAJ)"
mkdir -p "$PARTS"

echo "study.sbatch: shard ${SLURM_ARRAY_TASK_ID}/${SHARDS} of $STUDY on $(hostname -s)," \
     "job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID}, ${SLURM_CPUS_PER_TASK:-1} CPU(s)"
# exec: the program is then the step's main process, so Slurm's SIGTERM (scancel, time limit)
# reaches it once, directly, and its exit status becomes the task's without a shell in between.
exec "$OMNITRAJ" study "$STUDY" --db "$PARTS/shard-${SLURM_ARRAY_TASK_ID}.db" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" --jobs "${SLURM_CPUS_PER_TASK:-1}"
