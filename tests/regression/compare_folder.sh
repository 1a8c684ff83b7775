#!/usr/bin/env bash
# Folder mode of `mgdriver compare` over every shipped scene (issue 17 item 8): run each paths/*.path,
# compare the folder with reference/scenes.txt and the shipped reference/tolerances.txt in one call, and
# validate the JUnit and JSON reports (tests/regression/check_reports.py, the JSON against
# docs/compare/report.schema.json).  Usage: compare_folder.sh MGDRIVER SOURCE_DIR
set -euo pipefail
MGD=$1; SRC=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/runs"
scenes=()
for p in "$SRC"/paths/*.path; do
  s=$(basename "$p" .path)
  scenes+=("$s")
  "$MGD" run "$p" -o "$work/runs/$s.csv" >/dev/null
done
# The manifest names every shipped scene, in the order of paths/ (a scene added without a line fails here).
listed=$(grep -v '^#' "$SRC/reference/scenes.txt" | awk 'NF {print $1}' | paste -sd, -)
expected=$(IFS=,; echo "${scenes[*]}")
[ "$listed" = "$expected" ] || { echo "reference/scenes.txt lists $listed, paths/ has $expected"; exit 1; }
"$MGD" compare --runs "$work/runs" --manifest "$SRC/reference/scenes.txt" --tolerances "$SRC/reference/tolerances.txt" \
  --junit "$work/compare.xml" --json "$work/compare.json" --quiet
python3 "$SRC/tests/regression/check_reports.py" "$work/compare.xml" "$work/compare.json" --exit 0 \
  --scenes "$expected" --status pass
