#!/usr/bin/env bash
# Converged-run references for the shipped scenes without a closed form: cvode-bdf at rtol 1e-12
# (atol 1e-13), checked against arkode-dirk at the same tolerance (a different method); the script
# prints their largest difference per scene: max |a - b| / max |b| over the rows, worst column.
# Run from the repository root after building: bash reference/make_converged.sh [SCENE ...]
# (no arguments: every scene below; with arguments: only those).
set -euo pipefail
MGD=${MGD:-./build/mgdriver}
out=reference/converged
mkdir -p "$out"
cols=sxx_MPa,syy_MPa,szz_MPa,p_MPa,seq_MPa,U_J_kg,T_K,alpha,J
scenes=(copper_uniaxial_strain_1e3 copper_uniaxial_strain_1e5 pmma_uniaxial_strain_1e3 pmma_uniaxial_stress_1e3
        copper_hugoniot copper_shock_release copper_isentrope_ramp copper_cyclic_tension_compression
        copper_simple_shear_rotation copper_scgl_uniaxial_strain_1e5 tungsten_sl_uniaxial_strain_1e4
        pmma_nonlinear_uniaxial_strain_1e3 pmma_nonlinear2_uniaxial_stress_1e3 copper_hemgeos_uniaxial_strain_1e3
        simple_shear_gamma5_plastic_mgeos simple_shear_gamma5_plastic_hemgeos)
[ $# -gt 0 ] && scenes=("$@")
for scene in "${scenes[@]}"; do
  "$MGD" run "paths/$scene.path" --integrator cvode-bdf --rtol 1e-12 --atol 1e-13 -o "$out/$scene.csv" >/dev/null
  rm -f "$out/$scene.provenance.json"
  "$MGD" run "paths/$scene.path" --integrator arkode-dirk --rtol 1e-12 --atol 1e-13 -o "/tmp/$scene.dirk.csv" >/dev/null
  c=$cols
  case "$scene" in *uniaxial_stress*) c=sxx_MPa,p_MPa,seq_MPa,U_J_kg,T_K,alpha,J ;; esac  # syy = szz = 0: solver noise
  case $scene in simple_shear_gamma5_*) c=$c,sxy_MPa ;; esac  # their shear stress is the point of them
  worst=$( ("$MGD" compare "/tmp/$scene.dirk.csv" "$out/$scene.csv" --rtol 0 --atol 0 --columns $c 2>/dev/null || true) |
          awk '/scaled/ {for (i = 1; i <= NF; i++) if ($i == "scaled") print $(i + 1)}' | sort -g | tail -1)
  echo "$scene: arkode-dirk vs cvode-bdf at rtol 1e-12: largest max|a - b|/max|b| over columns $worst"
done
