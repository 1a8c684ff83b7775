#!/usr/bin/env bash
# Regression test of one shipped scene (NEML2-style: a stored reference with rtol + atol per column):
#   run_scene.sh MGDRIVER SOURCE_DIR SCENE REFERENCE [compare options...]
# runs paths/SCENE.path with the default integrator and compares the CSV with REFERENCE (every column
# of the reference), with the shipped tolerance file reference/tolerances.txt.
set -euo pipefail
MGD=$1; SRC=$2; SCENE=$3; REF=$4; shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$MGD" run "$SRC/paths/$SCENE.path" -o "$work/$SCENE.csv"
"$MGD" compare "$work/$SCENE.csv" "$SRC/$REF" --tolerances "$SRC/reference/tolerances.txt" "$@"
