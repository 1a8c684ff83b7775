#!/usr/bin/env bash
# CI job: the MPI build of mgdriver (OpenMPI from Debian) runs a 2-rank sweep whose summary must equal
# the single-process one (all columns but wall_s, the last).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v mpirun >/dev/null || ! dpkg -s libopenmpi-dev >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y libopenmpi-dev openmpi-bin
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cmake -B build-mpi -DMGD_MPI=ON -DMGD_BUILD_TESTS=OFF
cmake --build build-mpi -j2 --target mgdriver
work=$(mktemp -d)
args=(sweep paths/copper_uniaxial_strain_1e3.path --param S1=1.4:1.6:3 --param Ajc=80,90,100 --param Tmjc=1356,250 --jobs 1)
# Tmjc = 250 K is below the reference temperature: those members fail, on whichever rank they land.
./build/mgdriver "${args[@]}" -o "$work/single.csv" || [ $? = 1 ]
mpirun --oversubscribe -np 2 ./build-mpi/mgdriver "${args[@]}" -o "$work/mpi.csv" || [ $? = 1 ]
strip_wall() { awk -F, 'BEGIN{OFS=","} {NF = NF - 1; print}' "$1"; }
if diff <(strip_wall "$work/single.csv") <(strip_wall "$work/mpi.csv") >/dev/null; then
  echo "mpi: 2-rank summary equals the single-process summary ($(($(wc -l <"$work/mpi.csv") - 1)) members)"
else
  echo "mpi: summaries differ:"; diff <(strip_wall "$work/single.csv") <(strip_wall "$work/mpi.csv") | head; exit 1
fi
