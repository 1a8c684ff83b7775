#!/usr/bin/env bash
# `mgdriver compare` on the command line (issue 17): no silent pass, reports written on every outcome,
# one-line errors with exit 2, defaults that pass a shipped run, folder mode, --quiet, --plots.
# Usage: test_compare_cli.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
# shellcheck source=harness.sh
source "$SRC/tests/cli/harness.sh"
REPORTS="python3 $SRC/tests/regression/check_reports.py"

# A shipped run passes against its shipped reference with no options (per-unit defaults).
mkdir runs
for s in copper_uniaxial_strain_1e3 pmma_uniaxial_stress_1e3 copper_shock_release; do
  "$MGD" run "$SRC/paths/$s.path" -o "runs/$s.csv" >/dev/null 2>&1
  "$MGD" compare "runs/$s.csv" "$SRC/reference/converged/$s.csv" >out.txt 2>&1
  check "$s passes with the defaults" 0 $? "compare $s: 2[46] columns, 0 failed" out.txt
done
grep -q "PASS  U_J_kg.*default (J/kg)" out.txt; check "default tolerance named" 0 $?
REF=$SRC/reference/converged/copper_uniaxial_strain_1e3.csv
RUN=runs/copper_uniaxial_strain_1e3.csv

# A real drift fails: p + 0.1 %.
awk -F, -v OFS=, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "p_MPa") c = i; print; next} {$c = $c * 1.001; print}' \
  "$RUN" >drift.csv
"$MGD" compare drift.csv "$REF" >out.txt 2>&1; check "p + 0.1 % fails" 1 $? "FAIL  p_MPa" out.txt

# No silent pass: NaN cells, a deleted column.
awk -F, -v OFS=, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "T_K") c = i; print; next} {if (NR % 2) $c = "nan"; print}' \
  "$RUN" >nan.csv
"$MGD" compare nan.csv "$REF" >out.txt 2>&1; check "NaN cells fail" 1 $? "FAIL  T_K .*100 bad cells" out.txt
cut -d, -f21 --complement "$RUN" >noT.csv  # column 21 is T_K
head -1 noT.csv | grep -q T_K; check "T_K deleted" 1 $?
"$MGD" compare noT.csv "$REF" --junit miss.xml >out.txt 2>&1; check "missing column fails" 1 $? "FAIL  T_K .*missing from the run" out.txt
grep -q '<testcase name="T_K"' miss.xml; check "missing column in the JUnit" 0 $?

# Reports on every outcome: a stale report is replaced on a bad input; an unwritable report is exit 2.
"$MGD" compare "$RUN" "$REF" --junit stale.xml --json stale.json >out.txt 2>&1; check "good run writes reports" 0 $?
head -1 "$RUN" >header_only.csv
"$MGD" compare header_only.csv "$REF" --junit stale.xml --json stale.json >out.txt 2>&1
check "header-only run: exit 2" 2 $? "header_only.csv: error: no data rows" out.txt
grep -q 'errors="1"' stale.xml; check "stale JUnit replaced by the error" 0 $?
$REPORTS stale.xml stale.json --exit 2 --status error >out.txt 2>&1; check "error reports valid" 0 $? "reports: OK" out.txt
"$MGD" compare "$RUN" "$REF" --junit nodir/r.xml >out.txt 2>&1; check "JUnit in a missing folder: exit 2" 2 $? "cannot write the JUnit report" out.txt
"$MGD" compare "$RUN" "$REF" --bogus --junit stale.xml >out.txt 2>&1; check "unknown option: exit 2" 2 $?
grep -q 'command line' stale.xml; check "unknown option: the report says so" 0 $?

# One-line errors.
"$MGD" compare "$RUN" "$REF" --rtol -1 >out.txt 2>&1; check "--rtol -1" 2 $? "'--rtol': expected a finite number >= 0, got '-1'" out.txt
[ "$(wc -l <out.txt)" = 1 ]; check "--rtol -1: one line" 0 $?
"$MGD" compare runs "$REF" >out.txt 2>&1; check "folder as a file" 2 $? "runs: error: is a folder" out.txt
"$MGD" compare "$RUN" "$REF" --tol T_K=1e-3 --tol T_K=1e-4 >out.txt 2>&1; check "repeated --tol" 2 $? "given twice" out.txt
"$MGD" compare "$RUN" "$REF" --tol T_k=1e-3 >out.txt 2>&1; check "--tol typo" 2 $? "did you mean 'T_K'" out.txt
printf '* T_K rtol=1\n* p_MPa rtl=1\n' >bad_tol.txt
"$MGD" compare "$RUN" "$REF" --tolerances bad_tol.txt >out.txt 2>&1; check "tolerance file error" 2 $? "bad_tol.txt:2: error" out.txt

# A column name twice in a header (the review's extra 'alpha' holding 2 alpha + 1 was ignored): an input error.
awk -F, 'BEGIN { OFS = "," } NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "alpha") c = i; print $0, "alpha"; next }
         { print $0, 2 * $c + 1 }' "$RUN" >dup.csv
"$MGD" compare dup.csv "$REF" >out.txt 2>&1; check "duplicated column in the run" 2 $? "dup.csv:1: error: 'alpha': column name given twice" out.txt
"$MGD" compare "$REF" dup.csv >out.txt 2>&1; check "duplicated column in the reference" 2 $? "column name given twice" out.txt

# BOM and CRLF.
{ printf '\xef\xbb\xbf'; sed 's/$/\r/' "$RUN"; } >bom.csv
"$MGD" compare bom.csv "$REF" >out.txt 2>&1; check "BOM + CRLF accepted" 0 $? "0 failed" out.txt

# Tolerance file and --tol override: the drift passes with a loose p_MPa entry, --tol tightens it back.
printf 'copper_uniaxial_*  p_MPa  rtol=1e-2\n*  nonexistent_column  rtol=1\n' >tol.txt
"$MGD" compare drift.csv "$REF" --tolerances tol.txt >out.txt 2>&1; check "tolerance file loosens" 0 $? "tol.txt:1" out.txt
"$MGD" compare drift.csv "$REF" --tolerances tol.txt --tol p_MPa=1e-5 >out.txt 2>&1; check "--tol overrides" 1 $? "FAIL  p_MPa" out.txt

# Keys and grids: F11 decreasing; --same-grid.
"$MGD" compare "$RUN" "$REF" --key F11 >out.txt 2>&1; check "decreasing key F11" 0 $? "coverage\|0 failed" out.txt
awk 'NR == 1 || NR % 2 == 0' "$RUN" >coarse.csv
"$MGD" compare coarse.csv "$REF" --columns F11 >out.txt 2>&1; check "other grid: noted" 0 $? "note: the grids differ" out.txt
"$MGD" compare coarse.csv "$REF" --columns F11 --same-grid >out.txt 2>&1; check "--same-grid refuses" 1 $? "grids differ" out.txt

# --quiet prints nothing for a pass, the failing lines for a failure.
"$MGD" compare "$RUN" "$REF" --quiet >out.txt 2>&1; check "quiet pass" 0 $?
[ ! -s out.txt ]; check "quiet pass prints nothing" 0 $?
"$MGD" compare drift.csv "$REF" --quiet >out.txt 2>&1; check "quiet failure" 1 $? "FAIL  p_MPa" out.txt
grep -q PASS out.txt; check "quiet failure: no PASS lines" 1 $?

# Folder mode: a reference without its run fails; the reports name every file; --plots on failure.
mkdir refs
cp "$REF" refs/
cp "$SRC/reference/converged/pmma_uniaxial_stress_1e3.csv" refs/
cp "$SRC/reference/converged/copper_hugoniot.csv" refs/
"$MGD" compare --runs runs --references refs --junit f.xml --json f.json >out.txt 2>&1
check "folder: a reference without a run fails" 1 $? "compare copper_hugoniot: FAIL, no run" out.txt
grep -q "compare: 3 files, 2 passed, 1 failed, 0 errors" out.txt; check "folder summary" 0 $?
grep -q "note: no reference for run 'runs/copper_shock_release.csv'" out.txt; check "run without reference noted" 0 $?
$REPORTS f.xml f.json --exit 1 --scenes copper_hugoniot,copper_uniaxial_strain_1e3,pmma_uniaxial_stress_1e3 >out.txt 2>&1
check "folder reports valid" 0 $? "reports: OK (3 suites" out.txt
cp drift.csv runs/copper_uniaxial_strain_1e3.csv
rm refs/copper_hugoniot.csv
if command -v gnuplot >/dev/null; then
  "$MGD" compare --runs runs --references refs --plots plots --quiet >out.txt 2>&1; check "folder with a failure" 1 $?
  [ -s plots/copper_uniaxial_strain_1e3.p_MPa.svg ] && [ -s plots/copper_uniaxial_strain_1e3.p_MPa.diff.svg ]
  check "--plots draws the failing column" 0 $?
  [ ! -e plots/pmma_uniaxial_stress_1e3.p_MPa.svg ]; check "--plots draws no passing column" 0 $?
else
  echo "(gnuplot not installed: --plots not tested)"
fi

echo "cli.compare: $pass passed, $fail failed"
[ "$fail" = 0 ]
