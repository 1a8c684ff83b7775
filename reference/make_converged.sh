#!/usr/bin/env bash
# Converged-run references: every shipped scene without a closed form, run with the incremental
# integrator at 1e6 steps (first order: the error is about the difference to the 5e5-step run, which
# this script prints per scene as the largest relative difference over the compared columns).
# Run from the repository root after building: bash reference/make_converged.sh
set -euo pipefail
MGD=${MGD:-./build/mgdriver}
out=reference/converged
mkdir -p "$out"
for scene in copper_uniaxial_strain_1e3 copper_uniaxial_strain_1e5 pmma_uniaxial_strain_1e3 pmma_uniaxial_stress_1e3 \
             copper_hugoniot copper_isentrope_ramp copper_cyclic_tension_compression copper_simple_shear_rotation; do
  "$MGD" run "paths/$scene.path" --steps 1000000 -o "$out/$scene.csv" >/dev/null
  "$MGD" run "paths/$scene.path" --steps 500000 -o "/tmp/$scene.half.csv" >/dev/null
  echo "$scene: $( "$MGD" compare "/tmp/$scene.half.csv" "$out/$scene.csv" --rtol 0 --atol 0 --columns sxx_MPa,syy_MPa,p_MPa,seq_MPa,U_J_kg,T_K,alpha 2>/dev/null | tail -1 || true)"
done
