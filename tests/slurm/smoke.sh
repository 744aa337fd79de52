#!/bin/bash
# Smoke test of the fixture's cluster (SLURM_CONF set): srun of two tasks, a batch job, and two MPI ranks
# through PMIx. Usage: smoke.sh MPI_RANKS_PROGRAM
set -euo pipefail
program=$1
fail() {
  echo "smoke: $*" >&2
  exit 1
}

hosts=$(srun -n 2 hostname)
[[ $(wc -l <<<"$hosts") -eq 2 ]] || fail "srun -n 2 hostname printed: $hosts"

out=$(mktemp)
trap 'rm -f "$out"' EXIT
job=$(sbatch --parsable --output="$out" --wrap 'echo batch job $SLURM_JOB_ID done') || fail "sbatch --wrap failed"
for _ in $(seq 200); do
  [[ -n "$(squeue --noheader --jobs="$job" 2>/dev/null)" ]] || break
  sleep 0.1
done
grep -q "^batch job [0-9]* done$" "$out" || fail "the batch job wrote: $(cat "$out")"

ranks=$(srun -n 2 --mpi=pmix "$program" | sort)
[[ $ranks == $'rank 0 of 2\nrank 1 of 2' ]] || fail "srun --mpi=pmix -n 2: $ranks"
echo "smoke: srun, sbatch and srun --mpi=pmix work"
