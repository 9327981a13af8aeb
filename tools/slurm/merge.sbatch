#!/usr/bin/env bash
# Merges the shard databases of a sharded `omnitraj study` (tools/slurm/study.sbatch) into one:
#
#   OMNITRAJ=/path/to/omnitraj OUT=/abs/out.db PARTS=/abs/parts SHARDS=N \
#     sbatch --dependency=afterok:ARRAY_JOB --export=ALL,OMNITRAJ,OUT,PARTS,SHARDS \
#     tools/slurm/merge.sbatch
#
# SHARDS is optional: when set, the merge refuses to run unless $PARTS holds exactly
# shard-1.db ... shard-SHARDS.db, so a missing shard or a stale one from an earlier run with
# more shards is an error (exit 2) instead of a silently wrong merge.
#SBATCH --job-name=omnitraj-merge
set -euo pipefail

fail() { echo "merge.sbatch: $*" >&2; exit 2; }
[[ -n ${OUT:-} ]] || fail "OUT (the merged database) is not set: pass it with --export"
[[ -n ${PARTS:-} ]] || fail "PARTS (the folder of shard databases) is not set: pass it with --export"
[[ -d $PARTS ]] || fail "shard folder $PARTS does not exist"
OMNITRAJ=${OMNITRAJ:-omnitraj}
command -v "$OMNITRAJ" >/dev/null || fail "program '$OMNITRAJ' not found on $(hostname -s) (set OMNITRAJ)"

shopt -s nullglob
parts=("$PARTS"/shard-*.db)
(( ${#parts[@]} > 0 )) || fail "no shard databases in $PARTS"
if [[ -n ${SHARDS:-} ]]; then
  [[ $SHARDS =~ ^[1-9][0-9]*$ ]] || fail "SHARDS must be a positive integer, got '$SHARDS'"
  for ((i = 1; i <= SHARDS; i++)); do
    [[ -f $PARTS/shard-$i.db ]] || fail "shard $i of $SHARDS is missing: $PARTS/shard-$i.db"
  done
  (( ${#parts[@]} == SHARDS )) ||
    fail "$PARTS holds ${#parts[@]} shard databases, expected $SHARDS (stale shards from another run?)"
fi

echo "merge.sbatch: ${#parts[@]} shard(s) from $PARTS into $OUT on $(hostname -s)"
exec "$OMNITRAJ" study merge "$OUT" "$PARTS"/shard-*.db
