#!/usr/bin/env bash
# Command line of `mgdriver verify` (SPEC §7 exit codes): 0 all checks pass, 1 a check fails (named on
# its line), 2 bad input (missing file or column, bad option).   Usage: test_verify_cli.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
pass=0
fail=0
check() {  # check NAME EXPECTED_CODE ACTUAL_CODE [grep-pattern file]
  local name=$1 want=$2 got=$3
  if [ "$want" != "$got" ]; then
    echo "FAIL: $name: exit code $got, expected $want"; cat out.txt; fail=$((fail + 1)); return
  fi
  if [ $# -ge 5 ] && ! grep -q -- "$4" "$5"; then
    echo "FAIL: $name: output lacks '$4':"; cat "$5"; fail=$((fail + 1)); return
  fi
  pass=$((pass + 1))
}
P=$SRC/paths/pmma_uniaxial_stress_1e3.path

"$MGD" verify --help >out.txt 2>&1; check "verify --help" 0 $? "allow-missing" out.txt
"$MGD" run "$P" -o run.csv >/dev/null 2>&1; check "run" 0 $?
"$MGD" verify "$P" run.csv >out.txt 2>&1; check "verify a good run" 0 $? "^stress-targets .* PASS" out.txt
grep -q "^energy .* PASS" out.txt; check "energy line" 0 $?

# Corrupt szz of data row 81 (line 82) by 0.01 MPa: the stress target fails, exit 1.
szz=$(head -1 run.csv | tr ',' '\n' | grep -n '^szz_MPa$' | cut -d: -f1)
awk -F, -v OFS=, -v c="$szz" 'NR == 82 { $c = $c + 0.01 } { print }' run.csv >bad.csv
"$MGD" verify "$P" bad.csv >out.txt 2>&1; check "corrupted target" 1 $? "^stress-targets .* FAIL .*row 81" out.txt
"$MGD" verify "$P" bad.csv --tol 1e3 >out.txt 2>&1; check "--tol scales the tolerances" 0 $?

# A run at a looser rtol is allowed what it promises on its targets, 100 rtol of the stress scale (read from
# the provenance): copper in uniaxial stress at rtol 1e-4 misses syy = 0 by 3.7e-4 MPa, over the fixed 2.75e-4
# (1e-6 of the 275 MPa scale), within 2.75 MPa; a target missed by 5 MPa still fails.
CU=$SRC/tests/tolerance/copper_uniaxial_stress_1e3.path
"$MGD" run "$CU" --rtol 1e-4 -o cu4.csv >/dev/null 2>&1; check "copper uniaxial stress at rtol 1e-4" 0 $?
"$MGD" verify "$CU" cu4.csv >out.txt 2>&1; check "verify at the run's rtol" 0 $? "^stress-targets .* PASS" out.txt
check "verify names the run's rtol" 0 0 "rtol 0.0001 allows 100 rtol" out.txt
syy=$(head -1 cu4.csv | tr ',' '\n' | grep -n '^syy_MPa$' | cut -d: -f1)
awk -F, -v OFS=, -v c="$syy" 'NR == 82 { $c = $c + 5 } { print }' cu4.csv >cu4bad.csv
cp cu4.provenance.json cu4bad.provenance.json
"$MGD" verify "$CU" cu4bad.csv >out.txt 2>&1; check "a target 5 MPa off at rtol 1e-4" 1 $? "^stress-targets .* FAIL .*row 81" out.txt

# Missing column: exit 2 naming file and column; --allow-missing skips the checks that need it.
U=$(head -1 run.csv | tr ',' '\n' | grep -n '^U_J_kg$' | cut -d: -f1)
cut -d, -f"$U" --complement run.csv >noU.csv
"$MGD" verify "$P" noU.csv >out.txt 2>&1; check "missing column" 2 $? "noU.csv.*U_J_kg" out.txt
"$MGD" verify "$P" noU.csv --allow-missing >out.txt 2>&1; check "--allow-missing" 0 $? "^energy .*SKIP" out.txt
"$MGD" verify "$P" missing.csv >out.txt 2>&1; check "missing file" 2 $? "missing.csv" out.txt
"$MGD" verify "$P" run.csv --tol -1 >out.txt 2>&1; check "negative --tol" 2 $?
"$MGD" verify "$P" run.csv --alias U_J_kg >out.txt 2>&1; check "bad --alias" 2 $? "NAME=COLUMN" out.txt
"$MGD" verify "$P" >out.txt 2>&1; check "no RUN" 2 $?

# run --estimate-error: in the summary and the provenance; sweep --estimate-error: a summary column.
"$MGD" run "$P" -o est.csv --estimate-error --rtol 1e-6 --atol 1e-9 >out.txt 2>&1; check "run --estimate-error" 0 $? "^error estimate .*overall" out.txt
grep -q '"error_estimate": {"ok": true' est.provenance.json; check "estimate in the provenance" 0 $?
"$MGD" sweep "$P" --param Ep=1400,1600 --jobs 1 --estimate-error -o sw.csv >out.txt 2>&1; check "sweep --estimate-error" 0 $?
head -1 sw.csv | grep -q ',error_estimate$'; check "sweep error_estimate column" 0 $?

echo "verify cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
