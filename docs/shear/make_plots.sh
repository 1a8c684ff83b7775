#!/usr/bin/env bash
# Redraws docs/shear/simple_shear_gamma5.svg from fresh `mgdriver run` outputs of the four shipped paths
# paths/simple_shear_gamma5_{mgeos,hemgeos,plastic_mgeos,plastic_hemgeos}.path (default integrator) and the
# references they are tested against.  Needs gnuplot (the SVG is committed; CI does not draw it).
# Run from the repository root after building: bash docs/shear/make_plots.sh
# (`mgdriver plot` draws one run over one reference; this figure overlays four runs, hence the script.)
set -euo pipefail
MGD=${MGD:-./build/mgdriver}
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
for scene in mgeos hemgeos plastic_mgeos plastic_hemgeos; do
  "$MGD" run "paths/simple_shear_gamma5_$scene.path" -o "$runs/simple_shear_gamma5_$scene.csv" >/dev/null
done
gnuplot -e "run_dir='$runs'; out='docs/shear/simple_shear_gamma5.svg'" docs/shear/simple_shear_gamma5.gp
echo "wrote docs/shear/simple_shear_gamma5.svg"
