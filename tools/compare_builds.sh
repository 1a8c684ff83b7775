#!/bin/bash
# Byte equality of two builds on every shipped scene (issue 18: a refactoring must leave every result
# unchanged): each paths/*.path run by both binaries with the default integrator and with each other
# integrator of `mgdriver run --help`, the CSVs (or, for a failed run, the .partial.csv and the exit
# code) compared with cmp.
# Usage: tools/compare_builds.sh BASE_MGDRIVER NEW_MGDRIVER [SOURCE_DIR] [WORK_DIR]
# Prints one line per differing run and a summary "equal N different M exit-code-mismatch K"; exit 1
# if anything differs.
set -u
base=$(realpath "$1"); new=$(realpath "$2"); src=$(realpath "${3:-.}"); out=${4:-$(mktemp -d)}
# The integrator names as `run --help` lists them (integratorTable), one "NAME: summary" line each.
integrators="default $("$new" run --help | awk '/--integrator/ {on = 1; next} on && /^  --/ {on = 0} on && /^ +[a-z0-9-]+: / {sub(":", "", $1); print $1}' | tr '\n' ' ')"
mkdir -p "$out/base" "$out/new"
equal=0; different=0; mismatch=0
for p in "$src"/paths/*.path; do
  s=$(basename "$p" .path)
  for integ in $integrators; do
    [ "$integ" = cvode-bdf ] && continue  # the default
    opt=(); [ "$integ" != default ] && opt=(--integrator "$integ")
    (cd "$out/base" && "$base" run "$p" -o "$s.$integ.csv" "${opt[@]}" >/dev/null 2>&1); rb=$?
    (cd "$out/new" && "$new" run "$p" -o "$s.$integ.csv" "${opt[@]}" >/dev/null 2>&1); rn=$?
    if [ $rb != $rn ]; then mismatch=$((mismatch + 1)); echo "exit codes differ: $s $integ ($rb, $rn)"; continue; fi
    f=$s.$integ.csv; [ $rb != 0 ] && f=$s.$integ.partial.csv
    if cmp -s "$out/base/$f" "$out/new/$f"; then equal=$((equal + 1)); else different=$((different + 1)); echo "differs: $s $integ"; fi
  done
done
echo "integrators: $integrators"
echo "equal $equal different $different exit-code-mismatch $mismatch"
[ $different = 0 ] && [ $mismatch = 0 ]
