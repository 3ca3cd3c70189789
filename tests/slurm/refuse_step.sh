#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# CTest (label bad_input): a process of a Slurm job step of several tasks (srun -n N sets
# SLURM_STEP_NUM_TASKS and SLURM_PROCID, with or without PMI) is refused like an mpirun launch:
# exit 2, the message from task 0 only, nothing written. A batch script's own process (no step
# variables, SLURM_NTASKS alone) runs.
#   tests/slurm/refuse_step.sh GOUGE SCENE
set -uo pipefail
gouge="$1" scene="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for id in 0 1; do
  SLURM_STEP_NUM_TASKS=2 SLURM_PROCID=$id "$gouge" run "$scene" -o "$work/r$id.h5" > "$work/o$id.txt" 2>&1
  rc=$?
  [[ $rc -eq 2 ]] || { echo "FAIL: task $id exit $rc, not 2"; cat "$work/o$id.txt"; exit 1; }
  [[ ! -e "$work/r$id.h5" ]] || { echo "FAIL: task $id wrote a results file"; exit 1; }
done
grep -q "started as 2 processes" "$work/o0.txt" || { echo "FAIL: task 0 did not say why"; cat "$work/o0.txt"; exit 1; }
[[ ! -s "$work/o1.txt" ]] || { echo "FAIL: task 1 spoke too"; cat "$work/o1.txt"; exit 1; }
SLURM_NTASKS=2 SLURM_JOB_ID=1 "$gouge" run "$scene" -o "$work/batch.h5" --max-steps 5 -q > "$work/b.txt" 2>&1 ||
  { echo "FAIL: a batch script's process was refused"; cat "$work/b.txt"; exit 1; }
echo "a Slurm step of 2 tasks: refused (exit 2, said once, nothing written); a batch script's process runs"
