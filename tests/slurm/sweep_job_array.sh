#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# CTest (label slurm): a real single-node Slurm (tools/slurm_local: slurmctld and slurmd started
# here) runs a two-run sweep written by `tools/sweep --slurm` as one job array, to completion;
# submitted again, both tasks find their runs finished and skip them. Exit 77 (reported as
# skipped, with the reason) when slurm-wlm is not installed.
#   tests/slurm/sweep_job_array.sh SOURCE_DIR GOUGE_BINARY
set -euo pipefail
src="$1" gouge="$2"
if ! command -v slurmctld > /dev/null 2>&1 || ! command -v sbatch > /dev/null 2>&1; then
  echo "Slurm test skipped: slurm-wlm is not installed (tools/setup installs it)"
  exit 77
fi
work="$(mktemp -d)"
cleanup() { "$src/tools/slurm_local" stop "$work/slurm" > /dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT
"$src/tools/slurm_local" start "$work/slurm"
export SLURM_CONF="$work/slurm/slurm.conf"
cat > "$work/runs.csv" <<'CSV'
name,groups,normal_load,shear_velocity,plate_young
A,P,20 kPa,5e-2 mm/ms,5 MPa
B,P,28 kPa,5e-2 mm/ms,5 MPa
CSV
/usr/bin/python3 "$src/tools/sweep" --scene "$src/scenarios/demo.toml" --runs "$work/runs.csv" \
  --out "$work/out" --gouge "$gouge" --slurm "$work/job.sh" --slurm-cpus 1 --slurm-time 00:10:00 \
  -- --max-steps 300 -q
grep -q '^#SBATCH --array=0-1$' "$work/job.sh" || { echo "FAIL: no two-task array in job.sh"; cat "$work/job.sh"; exit 1; }
check_logs() {  # the task logs, for a failure message
  for f in "$work"/out/slurm-*.log; do echo "== $f"; tail -5 "$f"; done
}
if ! timeout 600 sbatch --wait "$work/job.sh"; then
  echo "FAIL: the job array failed"; check_logs; exit 1
fi
for run in A B; do
  /usr/bin/python3 - "$work/out/$run.h5" <<'PY' || { echo "FAIL: $run did not finish"; check_logs; exit 1; }
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert "wall_seconds" in f["meta"].attrs, "no /meta wall_seconds: the run did not end"
    cmd = f["meta"].attrs["command_line"]
    cmd = cmd.decode() if isinstance(cmd, bytes) else str(cmd)
    assert "--max-steps 300" in cmd and "--threads 1" in cmd, cmd
PY
done
[[ $(ls "$work"/out/slurm-*_0.log "$work"/out/slurm-*_1.log | wc -l) -eq 2 ]] || { echo "FAIL: task logs missing"; exit 1; }
grep -q 'fault.normal_load="20 kPa"' "$work"/out/slurm-*_0.log || { echo "FAIL: task 0 did not run A"; check_logs; exit 1; }
# Submitted again: each task finds its run finished.
rm -f "$work"/out/slurm-*.log
timeout 300 sbatch --wait "$work/job.sh" > /dev/null
[[ $(grep -l 'skipped (finished)' "$work"/out/slurm-*.log | wc -l) -eq 2 ]] || { echo "FAIL: a finished run was not skipped"; check_logs; exit 1; }
# srun of several tasks (no PMI: MpiDefault=none) is refused once, nothing written.
rc=0
timeout 120 srun -n 2 "$gouge" run "$src/scenarios/demo.toml" -o "$work/srun.h5" > "$work/srun.txt" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || { echo "FAIL: srun -n 2 gouge run exited $rc, not 2"; cat "$work/srun.txt"; exit 1; }
[[ $(grep -c "started as 2 processes" "$work/srun.txt") -eq 1 ]] || { echo "FAIL: srun message not once"; cat "$work/srun.txt"; exit 1; }
[[ ! -e "$work/srun.h5" ]] || { echo "FAIL: srun -n 2 wrote a results file"; exit 1; }
echo "slurm: a two-run sweep ran to completion as a job array on a local single-node Slurm, and skipped its finished runs when submitted again"
