#!/usr/bin/env bash
# Command-line contract (SPEC §7): exit codes 0/1/2, --help on every subcommand, errors naming file
# and line, outputs written aside (an existing output survives a failed or rejected run).
# Usage: test_cli.sh MGDRIVER SOURCE_DIR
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
    echo "FAIL: $name: exit code $got, expected $want"; fail=$((fail + 1)); return
  fi
  if [ $# -ge 5 ] && ! grep -q -- "$4" "$5"; then
    echo "FAIL: $name: output lacks '$4':"; cat "$5"; fail=$((fail + 1)); return
  fi
  pass=$((pass + 1))
}

"$MGD" --help >out.txt 2>&1; check "top-level --help" 0 $? "run" out.txt
"$MGD" run --help >out.txt 2>&1; check "run --help" 0 $? "PATHFILE" out.txt
"$MGD" check --help >out.txt 2>&1; check "check --help" 0 $? "PATHFILE" out.txt
"$MGD" compare --help >out.txt 2>&1; check "compare --help" 0 $? "junit" out.txt
"$MGD" plot --help >out.txt 2>&1; check "plot --help" 0 $? "preset" out.txt
"$MGD" bench --help >out.txt 2>&1; check "bench --help" 0 $? "quick" out.txt
"$MGD" sweep --help >out.txt 2>&1; check "sweep --help" 0 $? "param" out.txt
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param Nope=1,2 -o sw.csv >out.txt 2>&1
check "sweep unknown parameter" 2 $? "did you mean" out.txt
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,40 --param Yield=50,60 -o sw.csv >out.txt 2>&1
check "sweep: one parameter twice" 2 $? "'Yield' is given twice" out.txt
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" -o no_such_folder/x.csv >out.txt 2>&1
check "run -o into a missing folder" 2 $? "no folder 'no_such_folder'" out.txt
"$MGD" >out.txt 2>&1; check "no subcommand" 2 $?
"$MGD" frobnicate >out.txt 2>&1; check "unknown subcommand" 2 $?
"$MGD" run >out.txt 2>&1; check "run without PATHFILE" 2 $? "PATHFILE" out.txt
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --steps -5 >out.txt 2>&1; check "negative --steps" 2 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --integrator nope >out.txt 2>&1
check "unknown integrator" 2 $? "unknown integrator" out.txt
"$MGD" run missing.path >out.txt 2>&1; check "missing file" 2 $? "missing.path" out.txt

# A good run writes the CSV and its provenance, prints a summary.
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" -o good.csv >out.txt 2>&1; check "good run" 0 $? "final:" out.txt
head -1 good.csv | grep -q '^t_s,F11,F12,F13,F21,F22,F23,F31,F32,F33,J,sxx_MPa,syy_MPa,szz_MPa,syz_MPa,sxz_MPa,sxy_MPa,p_MPa,seq_MPa,U_J_kg,T_K,alpha,phi_J_kg'
check "CSV header" 0 $?
[ "$(wc -l <good.csv)" = 202 ]; check "201 rows + header" 0 $?
# Output times ending before the path's end: the summary says its state is the last row's, not the final one
sed 's/^ *Output rows .*/  Output times 0 5e-5/' "$SRC/paths/pmma_uniaxial_strain_1e3.path" >early.path
"$MGD" run early.path -o early.csv >out.txt 2>&1; check "early Output times: last row, not final" 0 $? "^last row: t = 5e-05 s" out.txt
grep -q '"integrator": "cvode-bdf"' good.provenance.json; check "provenance sidecar (default integrator)" 0 $?
ls ./*.tmp-* >/dev/null 2>&1; check "no temporary left" 2 $?
"$MGD" check "$SRC/paths/copper_uniaxial_strain_1e3.path" >out.txt 2>&1; check "check" 0 $? "HEL" out.txt

# Bad input: exit 2, message with file:line, existing output untouched.
echo "precious" >keep.csv
sed 's/^  Cjc 0.025/  Cjcc 0.025/' "$SRC/paths/copper_uniaxial_strain_1e3.path" >bad.path
"$MGD" run bad.path -o keep.csv >out.txt 2>&1; check "misspelled keyword" 2 $? "bad.path:15: error: 'Cjcc'.*did you mean 'Cjc'" out.txt
[ "$(cat keep.csv)" = precious ]; check "output untouched after bad input" 0 $?

# A run that fails (explicit step drives T negative): exit 1, partial rows aside, output untouched.
cat >fail.path <<'P'
Material "cu","Copper","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G 0
  Cv 385
Done
Path
  Output every
  Ramp 1e-3 F11 1.2
  Ramp 1e-3 F11 3
Done
P
"$MGD" run fail.path -o keep.csv --steps 3 >out.txt 2>&1; check "failed run" 1 $? "segment 2 (Ramp, line 12)" out.txt
[ "$(cat keep.csv)" = precious ]; check "output untouched after failed run" 0 $?
[ -s keep.partial.csv ]; check "partial file written" 0 $?

# Tables: unreadable file, non-increasing times, a first row that does not continue F: exit 2, file:line.
sed -n '/^Material/,/^Done/p' "$SRC/paths/copper_uniaxial_strain_1e3.path" >mat.txt
printf 't_s,F11\n0,1\n1e-4,0.95\n1e-4,0.9\n' >badtimes.csv
printf 't_s,F11\n0,0.9\n1e-4,0.95\n' >mismatch.csv
printf 't_s,F11,T_K\n0,1,298\n1e-4,0.95,310\n' >good.csv
for t in missing badtimes mismatch good; do
  { cat mat.txt; printf 'Path\n  Output rows 5\n  Table %s.csv\nDone\n' "$t"; } >"tab_$t.path"
done
"$MGD" run tab_missing.path -o keep.csv >out.txt 2>&1; check "table file missing" 2 $? "tab_missing.path:20: error: 'Table': cannot read the table file" out.txt
"$MGD" run tab_badtimes.path -o keep.csv >out.txt 2>&1; check "table times not increasing" 2 $? "badtimes.csv:4: error: 't_s': times must be increasing" out.txt
"$MGD" run tab_mismatch.path -o keep.csv >out.txt 2>&1; check "table first row" 2 $? "first row F differs" out.txt
"$MGD" run tab_good.path -o tab.csv >out.txt 2>&1; check "table runs" 0 $? "final:" out.txt
[ "$(cat keep.csv)" = precious ]; check "output untouched after table errors" 0 $?

# run --columns: exactly the asked columns, in the CSV's order, with the full run's values.
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" -o cols.csv --columns p_MPa,t_s >out.txt 2>&1; check "run --columns" 0 $?
[ "$(head -1 cols.csv)" = "t_s,p_MPa" ]; check "run --columns header" 0 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" -o full.csv >out.txt 2>&1
# p_MPa is column 18 of the full CSV; 1e-9 relative (skipping T changes the integrator's steps, not the answer)
awk -v a="$(tail -1 cols.csv | cut -d, -f2)" -v b="$(tail -1 full.csv | cut -d, -f18)" \
  'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b != 0 && d <= 1e-9 * (b < 0 ? -b : b)) }'
check "run --columns values" 0 $?

# sweep --each: one CSV per member, whose last row is the member's final state in SUMMARY.csv (the
# same digits), and whose row count is the run's (101 rows by default plus the header).
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,50 --jobs 1 -o each.csv --each each >out.txt 2>&1
check "sweep --each" 0 $?
lastcol() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i } NR > 1 { v = $c } END { print v }' "$1"; }
for m in 0 1; do
  f=each/member_00000$m.csv
  [ "$(wc -l <"$f")" = 202 ]; check "sweep --each member $m rows" 0 $?
  want=$(awk -F, -v m=$((m + 2)) 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "sxx_MPa") c = i } NR == m { print $c }' each.csv)
  [ -n "$want" ] && [ "$(lastcol "$f" sxx_MPa)" = "$want" ]; check "sweep --each member $m equals its summary row" 0 $?
done
# yield 30 < 50: the lower-yield member ends with the lower seq.
s0=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "seq_MPa") c = i } NR == 2 { print $c }' each.csv)
s1=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "seq_MPa") c = i } NR == 3 { print $c }' each.csv)
awk -v a="$s0" -v b="$s1" 'BEGIN { exit !(a < b) }'; check "sweep: lower yield, lower final seq" 0 $?

# Tolerances looser than 1e-3 are refused (not error-controlled; README, Integrators), in every command.
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --rtol 1e-2 -o bad.csv >out.txt 2>&1
check "run --rtol 1e-2 refused" 2 $? "expected a number > 0 and <= 1e-3" out.txt
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --rtol 1e-3 -o loose.csv >out.txt 2>&1; check "run --rtol 1e-3 accepted" 0 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --atol 1e-2 -o bad.csv >out.txt 2>&1
check "run --atol 1e-2 refused" 2 $? "expected a number > 0 and <= 1e-3" out.txt
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --rtol nan -o bad.csv >out.txt 2>&1; check "run --rtol nan refused" 2 $?
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,50 --rtol 0.5 -o bad.csv >out.txt 2>&1
check "sweep --rtol 0.5 refused" 2 $? "<= 1e-3" out.txt
"$MGD" hugoniot "$SRC/paths/copper_hugoniot.path" --up 100:200:2 --atol 1 -o bad.csv >out.txt 2>&1
check "hugoniot --atol 1 refused" 2 $? "<= 1e-3" out.txt

# --sensitivity (issue 13): the derivative columns after the normal ones; bad names and integrators are usage errors.
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --sensitivity yield,Temperature --columns t_s,sxx_MPa -o sens.csv >out.txt 2>&1
check "run --sensitivity" 0 $?
[ "$(head -1 sens.csv)" = "t_s,sxx_MPa,dsxx_MPa/dyield,dsxx_MPa/dTemperature" ]; check "run --sensitivity header" 0 $?
grep -q '"sensitivities": \["yield", "Temperature"\]' sens.provenance.json; check "run --sensitivity provenance" 0 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --sensitivity Ajc -o bad.csv >out.txt 2>&1
check "run --sensitivity not in the material" 2 $? "'Ajc' is not a numeric property" out.txt
grep -q "belongs to JohnsonCook hardening; this material has Linear" out.txt; check "run --sensitivity: another law's keyword" 0 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --sensitivity YIELD --columns t_s,sxx_MPa -o sens2.csv >out.txt 2>&1
[ "$(head -1 sens2.csv)" = "t_s,sxx_MPa,dsxx_MPa/dyield" ]; check "run --sensitivity: columns spelled as the keyword" 0 $?
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --sensitivity yield,Yield -o bad.csv >out.txt 2>&1
check "run --sensitivity: one parameter twice in two cases" 2 $? "given twice" out.txt
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param Ajc=80,90 --jobs 1 -o bad.csv >out.txt 2>&1
check "sweep --param another law's keyword" 2 $? "not a property of material 'pmma'.*belongs to JohnsonCook hardening; this material has Linear" out.txt
"$MGD" run "$SRC/paths/pmma_uniaxial_strain_1e3.path" --sensitivity yield --integrator arkode-dirk -o bad.csv >out.txt 2>&1
check "run --sensitivity with ARKODE" 2 $? "needs a CVODE integrator" out.txt
# arkode-dirk refuses a hardening exponent in [0.85, 1) at the exponent's line (README, Integrators); 0.84 runs.
dirk_case="$SRC/tests/physics_fuzz/cases/029_arkode_dirk_nonlinear2_xi_uniaxial_stress_newton.path"
"$MGD" run "$dirk_case" --integrator arkode-dirk -o bad.csv >out.txt 2>&1
check "arkode-dirk refuses nhard 0.93" 2 $? "029_arkode_dirk_nonlinear2_xi_uniaxial_stress_newton.path:[0-9]*: error: 'nhard': is 0.933844: arkode-dirk does not integrate" out.txt
sed 's/^  nhard 0.933844/  nhard 0.84/' "$dirk_case" > dirk084.path
"$MGD" run dirk084.path --integrator arkode-dirk --rtol 1e-6 -o dirk084.csv >out.txt 2>&1
check "arkode-dirk runs nhard 0.84" 0 $?
# Linear softening steeper than -3G (review 4, D3): exit 1 naming the snap-back, not "tighten --rtol".
cat > soften.path <<'PATHEOF'
Material "pm","PMMA","HEMGEOSMaterial"
  C0 2300
  S1 1.82
  gamma0 1.82
  rho 1.18
  G 1075
  Cv 1466
  hardening Linear
  yield 60
  Khard -100
  yieldMin 30
Done
Path "pm"
  Temperature 298
  Output rows 51
  Ramp 1e-4 F11 0.85 syy 0 szz 0
Done
PATHEOF
"$MGD" run soften.path -o soften.csv >out.txt 2>&1
check "softening faster than -3G" 1 $? "d sigma_y/d alpha = -6000 MPa at alpha = 0, at or below -3G = -3225 MPa" out.txt
sed -i 's/Khard -100/Khard -50/' soften.path
"$MGD" run soften.path -o soften.csv >out.txt 2>&1
check "softening gentler than -3G runs" 0 $?
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,50 --sensitivity yieldd --jobs 1 -o bad.csv >out.txt 2>&1
check "sweep --sensitivity bad name" 2 $? "did you mean 'yield'" out.txt
"$MGD" sweep "$SRC/paths/pmma_uniaxial_strain_1e3.path" --param yield=30,50 --sensitivity yield --jobs 1 -o ssum.csv >out.txt 2>&1
check "sweep --sensitivity" 0 $? "dsxx_MPa/dyield" ssum.csv

echo "cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
