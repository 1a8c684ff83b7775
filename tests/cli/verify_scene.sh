#!/usr/bin/env bash
# mgdriver verify on one shipped scene's default output:  verify_scene.sh MGDRIVER SOURCE_DIR SCENE
# runs paths/SCENE.path with the default integrator and settings, then `mgdriver verify` on the CSV
# (which must exit 0: every invariant of the model holds on every row).
set -euo pipefail
MGD=$1; SRC=$2; SCENE=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$MGD" run "$SRC/paths/$SCENE.path" -o "$work/$SCENE.csv" >/dev/null
"$MGD" verify "$SRC/paths/$SCENE.path" "$work/$SCENE.csv"
