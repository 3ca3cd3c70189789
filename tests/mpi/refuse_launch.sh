#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# CTest (label mpi): `mpirun -np N gouge run SCENE` (N > 1) is refused until the distributed
# engine exists: exit 2 from every rank, the message once, no results file, the scene untouched.
#   tests/mpi/refuse_launch.sh MPIEXEC GOUGE SCENE NP
set -uo pipefail
mpiexec="$1" gouge="$2" scene="$3" np="$4"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
before="$(sha256sum "$scene")"
"$mpiexec" -np "$np" --oversubscribe "$gouge" run "$scene" -o "$work/run.h5" > "$work/out.txt" 2>&1
rc=$?
[[ $rc -eq 2 ]] || { echo "FAIL: exit $rc, not 2"; cat "$work/out.txt"; exit 1; }
n=$(grep -c "started as $np processes" "$work/out.txt")
[[ $n -eq 1 ]] || { echo "FAIL: the message $n times, not once"; cat "$work/out.txt"; exit 1; }
[[ ! -e "$work/run.h5" ]] || { echo "FAIL: a results file was written"; exit 1; }
[[ "$(sha256sum "$scene")" == "$before" ]] || { echo "FAIL: the scene changed"; exit 1; }
echo "mpirun -np $np gouge run: refused once, exit 2, nothing written"
