#!/usr/bin/env bash
# Submits a sharded `omnitraj study` to Slurm: a job array with one shard per task
# (tools/slurm/study.sbatch), then the merge (tools/slurm/merge.sbatch), which runs only when
# every shard exited 0 (afterok) and is cancelled by Slurm when one did not.
#
#   tools/slurm/submit_study.sh STUDY.json SHARDS OUT.db [extra sbatch args...]
#
# The extra arguments go to both submissions (e.g. --partition=P --account=A --time=2:00:00);
# --cpus-per-task=C there also becomes each shard's --jobs C.
# env: OMNITRAJ  the program (default: omnitraj on PATH; a path is made absolute)
#      PARTS     folder for the shard databases (default: OUT without .db, plus .parts)
#      LOGS      folder for the job logs (default: PARTS/logs)
#      MAX_PARALLEL  at most this many shards at once (sbatch --array=1-N%M)
# Prints "array_job=ID" and "merge_job=ID" on stdout; everything else goes to stderr.
# A shard that exits 1 (interrupted: scancel, or study.sbatch's SIGTERM a minute before the time
# limit) keeps its finished runs; the same command again resumes every shard where it stopped
# (finished runs are skipped) and then merges.
# Exit status: 0 submitted, 2 bad arguments or missing files, 1 sbatch refused a submission.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage="usage: $0 STUDY.json SHARDS OUT.db [extra sbatch args...]"
fail() { echo "submit_study.sh: $*" >&2; exit 2; }

(( $# >= 3 )) || { echo "$usage" >&2; fail "expected at least 3 arguments, got $#"; }
study=$1 shards=$2 out=$3
shift 3

[[ -f $study && -r $study ]] || fail "study file '$study' does not exist or is not readable"
[[ $shards =~ ^[1-9][0-9]*$ ]] || fail "SHARDS must be a positive integer, got '$shards'"
[[ -n $out && $out != */ ]] || fail "OUT.db must name a file, got '$out'"
out_dir=$(dirname "$out")
[[ -d $out_dir ]] || fail "folder of the output database '$out_dir' does not exist"
# `omnitraj study merge` refuses to overwrite: better to say so now than after the whole study.
[[ ! -e $out ]] || fail "output database '$out' already exists (the merge will not overwrite it)"
[[ -z ${MAX_PARALLEL:-} || $MAX_PARALLEL =~ ^[1-9][0-9]*$ ]] ||
  fail "MAX_PARALLEL must be a positive integer, got '$MAX_PARALLEL'"
for f in study.sbatch merge.sbatch; do
  [[ -r $here/$f ]] || fail "$here/$f is missing"
done
command -v sbatch >/dev/null || fail "sbatch not found: is this a Slurm submit host?"

# The jobs may start in another working directory (--chdir) or on another node: absolute paths.
abspath() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
study=$(abspath "$study")
out=$(abspath "$out")
parts=${PARTS:-${out%.db}.parts}
logs=${LOGS:-$parts/logs}
omnitraj=${OMNITRAJ:-omnitraj}
if [[ $omnitraj == */* ]]; then
  [[ -x $omnitraj && -f $omnitraj ]] || fail "OMNITRAJ='$omnitraj' is not an executable file"
  omnitraj=$(abspath "$omnitraj")
else
  # A bare name is looked up on the nodes; insist it exists here too, so a typo fails now.
  command -v "$omnitraj" >/dev/null ||
    fail "'$omnitraj' is not on PATH (set OMNITRAJ to the program's path, e.g. build/bin/omnitraj)"
fi
mkdir -p "$parts" "$logs"
parts=$(cd "$parts" && pwd)
logs=$(cd "$logs" && pwd)

# Values travel in the environment and --export names them without values: --export splits its
# argument at commas, so a path with a comma in it would be cut if written inline.
export OMNITRAJ=$omnitraj STUDY=$study PARTS=$parts SHARDS=$shards OUT=$out

# --parsable prints "ID" or "ID;CLUSTER".
array_out=$(sbatch --parsable --array="1-$shards${MAX_PARALLEL:+%$MAX_PARALLEL}" \
  --output="$logs/study-%A_%a.out" --export=ALL,OMNITRAJ,STUDY,PARTS,SHARDS \
  "$@" "$here/study.sbatch") || { echo "submit_study.sh: sbatch refused the shard array" >&2; exit 1; }
array_job=${array_out%%;*}

# --kill-on-invalid-dep: if a shard fails the merge is cancelled instead of pending forever.
if ! merge_out=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$logs/merge-%j.out" --export=ALL,OMNITRAJ,OUT,PARTS,SHARDS \
  "$@" "$here/merge.sbatch"); then
  # Without its merge the array would run for nothing: take it back so a resubmission is clean.
  echo "submit_study.sh: sbatch refused the merge; cancelling array job $array_job" >&2
  scancel "$array_job" || true
  exit 1
fi
merge_job=${merge_out%%;*}

echo "submit_study.sh: $shards shard(s) of $study as array job $array_job, merge job $merge_job" \
     "-> $out (shards in $parts, logs in $logs)" >&2
echo "array_job=$array_job"
echo "merge_job=$merge_job"
