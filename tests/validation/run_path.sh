#!/usr/bin/env bash
# Validation of a path file that is not a shipped scene (tests/validation/*.path):
#   run_path.sh MGDRIVER PATHFILE REFERENCE [compare options...]
set -euo pipefail
MGD=$1; PATHFILE=$2; REF=$3; shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$MGD" run "$PATHFILE" -o "$work/out.csv"
"$MGD" compare "$work/out.csv" "$REF" "$@"
