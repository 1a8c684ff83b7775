#!/usr/bin/env bash
# The MPI sweep (README "Parameter studies"): with an MGD_MPI build, a 2-rank `mpirun` sweep must write
# the same SUMMARY.csv as one process (every column but wall_s, the last), failing members included,
# and its first member's final sxx must be the direct run's (`mgdriver run` of the same scene with the
# member's values written into it).  Registered by tests/CMakeLists.txt only when MGD_MPI is ON;
# without mpirun the test is skipped (exit 77).
# Usage: test_sweep_mpi.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
command -v mpirun >/dev/null || { echo "skipped: no mpirun on PATH"; exit 77; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
args=(sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,40,50 --param G=0,1000 --jobs 1)
"$MGD" "${args[@]}" -o single.csv >single.log 2>&1 || { echo "FAIL: single-process sweep"; cat single.log; exit 1; }
mpirun --oversubscribe -np 2 "$MGD" "${args[@]}" -o mpi.csv >mpi.log 2>&1 || { echo "FAIL: 2-rank sweep"; cat mpi.log; exit 1; }
strip_wall() { awk -F, 'BEGIN{OFS=","} {NF = NF - 1; print}' "$1"; }
if ! diff <(strip_wall single.csv) <(strip_wall mpi.csv); then echo "FAIL: the summaries differ"; exit 1; fi
[ "$(wc -l <mpi.csv)" = 7 ] || { echo "FAIL: expected 6 members"; cat mpi.csv; exit 1; }
# Member 0 (yield 30, G 0) against a direct run of the scene with those values in its text.
sed -e 's/^\( *yield\) .*/\1 30/' -e 's/^\( *G\) .*/\1 0/' "$SRC/paths/pmma_uniaxial_strain_1e3.path" >direct.path
"$MGD" run direct.path -o direct.csv >direct.log 2>&1 || { echo "FAIL: direct run"; cat direct.log; exit 1; }
col() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i } NR > 1 { v = $c } END { print v }' "$1"; }
want=$(col direct.csv sxx_MPa)
got=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "sxx_MPa") c = i } NR == 2 { print $c }' mpi.csv)
[ -n "$want" ] && [ "$want" = "$got" ] || { echo "FAIL: member 0 sxx $got, direct run $want"; exit 1; }
echo "sweep.mpi: 2-rank summary equals the single-process one; member 0 equals the direct run (sxx $got MPa)"
