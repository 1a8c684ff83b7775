#!/usr/bin/env bash
# mgdriver verify on one scene's default output:  verify_scene.sh MGDRIVER SOURCE_DIR SCENE [DIR]
# runs DIR/SCENE.path (DIR relative to SOURCE_DIR, default paths: the shipped scenes) with the default
# integrator and settings, then `mgdriver verify` on the CSV (which must exit 0: every invariant of the
# model holds on every row).
set -euo pipefail
MGD=$1; SRC=$2; SCENE=$3; DIR=${4:-paths}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$MGD" run "$SRC/$DIR/$SCENE.path" -o "$work/$SCENE.csv" >/dev/null
"$MGD" verify "$SRC/$DIR/$SCENE.path" "$work/$SCENE.csv"
