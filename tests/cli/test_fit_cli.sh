#!/usr/bin/env bash
# Command line of `mgdriver fit` (issue 13 items 2-4): its outputs, bad input (exit 2 with file:line or a clear
# message), a fit that does not converge (exit 1, the best point's report kept), and the README's worked
# example (README "Fitting").   Usage: test_fit_cli.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
. "$SRC/tests/cli/harness.sh"

# A cheap model: PMMA (Linear hardening) in uniaxial strain, 41 rows; its own run is the data.
sed 's/Output rows 201/Output rows 41/' "$SRC/paths/pmma_uniaxial_strain_1e3.path" >pmma.path
"$MGD" run pmma.path -o truth.csv >out.txt 2>&1; check "truth run" 0 $?
fitfile() {  # fitfile NAME PARAMETER-LINES... : NAME.fit with those lines and the curve dataset
  local name=$1; shift
  printf '%s\n' "$@" >"$name.fit"
  echo 'Dataset curve pmma.path truth.csv x=t_s y=seq_MPa' >>"$name.fit"
}

# A fit that works: outputs and the report's parts
fitfile good 'Parameter yield 30 5:100' 'Parameter Ep 2000 100:5000' 'Rtol 1e-8'
plot=()
command -v gnuplot >/dev/null && plot=(--plot plots)
"$MGD" fit good.fit -o good_out "${plot[@]}" >out.txt 2>&1; check "fit" 0 $? "converged" out.txt
cp out.txt good.txt
check "report: standard errors" 0 0 "std error" out.txt
check "report: correlation" 0 0 "correlation" out.txt
check "report: rms per dataset" 0 0 "rms (model - data)" out.txt
check "report: iterations and model evaluations" 0 0 "model evaluations" out.txt
check "material block: fitted yield line" 0 0 "^  yield [0-9.]*    # fitted, std error" good_out/material.mat
check "material block: ends with Done" 0 0 "^Done" good_out/material.mat
check "data vs fit CSV" 0 0 "^t_s,seq_MPa,sigma,model,residual" good_out/1_truth.csv
[ "$(wc -l <good_out/1_truth.csv)" = 42 ]; check "data vs fit CSV: 41 rows" 0 $?
check "report.txt" 0 0 "converged" good_out/report.txt
# the fitted block parses: a path with it runs
{ cat good_out/material.mat; sed -n '/^Path/,$p' pmma.path; } >refit.path
"$MGD" check refit.path >out.txt 2>&1; check "fitted block parses" 0 $?
if [ ${#plot[@]} -gt 0 ]; then
  check "--plot" 0 0 "wrote plots/1_truth.svg" good.txt
  [ -s plots/1_truth.svg ]; check "--plot: the SVG" 0 $?
fi

# Two datasets (the same data twice, weights 3 and 1): the same optimum as one, a residual vector of 82, and
# the report and a CSV for each
fitfile two 'Parameter yield 30 5:100' 'Parameter Ep 2000 100:5000' 'Rtol 1e-8'
sed -i 's/y=seq_MPa$/y=seq_MPa weight=3/' two.fit
echo 'Dataset curve pmma.path truth.csv x=t_s y=seq_MPa:seq_MPa' >>two.fit
"$MGD" fit two.fit -o two_out >out.txt 2>&1; check "two datasets" 0 $? "82 residuals" out.txt
check "two datasets: the second's rms" 0 0 "dataset 2 (curve truth.csv): 41 points" out.txt
check "two datasets: weight" 0 0 "weight 3" out.txt
[ -s two_out/1_truth.csv ] && [ -s two_out/2_truth.csv ]; check "two datasets: a CSV each" 0 $?
python3 -c "
import sys
a = [l.split() for l in open('good_out/report.txt') if l.startswith('  yield ') or l.startswith('  Ep ')]
b = [l.split() for l in open('two_out/report.txt') if l.startswith('  yield ') or l.startswith('  Ep ')]
sys.exit(0 if all(abs(float(x[1]) - float(y[1])) <= 1e-6 * abs(float(x[1])) for x, y in zip(a, b)) else 1)"
check "two datasets: the same optimum" 0 $?

# Material FILE: the dataset drives that material (here PMMA with yield 55 MPa) and the report prints its block
sed -n '/^Material/,/^Done/p' pmma.path | sed 's/^  yield 40/  yield 55/' >pmma55.mat
fitfile withmat 'Parameter Ep 2000 100:5000' 'Material pmma55.mat'
"$MGD" fit withmat.fit -o withmat_out >out.txt 2>&1; check "Material line" 0 $? "converged" out.txt
check "Material line: its block, its yield" 0 0 "^  yield 55" withmat_out/material.mat
check "Material line: the fitted Ep" 0 0 "^  Ep [0-9.]*    # fitted" withmat_out/material.mat
printf 'Material nothere.mat\n' >>withmat.fit
"$MGD" fit withmat.fit >out.txt 2>&1; check "Material line twice" 2 $? "withmat.fit:4: .*given twice" out.txt

# Bad input: exit 2 with file:line
fitfile nokey 'Parameter yield 30 5:100' 'Parameter Epp 2000 100:5000'
"$MGD" fit nokey.fit >out.txt 2>&1; check "parameter not in the material" 2 $? "nokey.fit:2: error: 'Epp'.*did you mean 'Ep'" out.txt
fitfile looserol 'Parameter yield 30 5:100' 'Rtol 1e-2'
"$MGD" fit looserol.fit >out.txt 2>&1; check "Rtol above 1e-3" 2 $? "looserol.fit:2: error: .Rtol.: expected a number > 0 and <= 1e-3" out.txt
fitfile reversed 'Parameter yield 30 100:5'
"$MGD" fit reversed.fit >out.txt 2>&1; check "reversed bounds" 2 $? "reversed.fit:1: error: 'yield'.*reversed" out.txt
fitfile outside 'Parameter yield 300 5:100'
"$MGD" fit outside.fit >out.txt 2>&1; check "start outside the bounds" 2 $? "outside.fit:1: .*outside the bounds" out.txt
printf 'Parameter C0 4200 3000:5000\nDataset shock %s %s strengthless up=3000:200\n' "$SRC/materials/copper.mat" \
  "$SRC/reference/hugoniot/copper_marsh1980.csv" >upback.fit
"$MGD" fit upback.fit >out.txt 2>&1; check "reversed up range" 2 $? "upback.fit:2: .*3000:200 is reversed" out.txt
printf 'Parameter yield 30 5:100\nDataset curve pmma.path truth.csv x=t_s y=seq_MPa:nope\n' >nocol.fit
"$MGD" fit nocol.fit >out.txt 2>&1; check "missing dataset column" 2 $? "nocol.fit:2: .*no column 'nope'" out.txt
printf 't_s,seq_MPa\n' >empty.csv
printf 'Parameter yield 30 5:100\nDataset curve pmma.path empty.csv x=t_s y=seq_MPa\n' >empty.fit
"$MGD" fit empty.fit >out.txt 2>&1; check "empty dataset" 2 $? "empty.fit:2: .*no data points" out.txt
printf 'Parameter yield 30 5:100\nDataset curve pmma.path truth.csv x=t_s y=sxx\n' >badrun.fit
"$MGD" fit badrun.fit >out.txt 2>&1; check "not a run column" 2 $? "badrun.fit:2: error: 'sxx'.*sxx_MPa" out.txt
printf 'Parameter yield 30 5:100\nDataset curve pmma.path truth.csv x=t_s y=seq_MPa\nJacobian exact\n' >badjac.fit
"$MGD" fit badjac.fit >out.txt 2>&1; check "unknown Jacobian" 2 $? "badjac.fit:3: .*sensitivity, fd, fd-central or auto" out.txt
# kCond is stored and unused at a single point: its Jacobian column is zero (rank 1 of 2)
fitfile undetermined 'Parameter yield 30 5:100' 'Parameter kCond 0.2 0.01:10'
"$MGD" fit undetermined.fit >out.txt 2>&1; check "undetermined parameter" 2 $? "undetermined.fit:2: error: 'kCond'.*cannot determine kCond.*rank 1 of 2" out.txt
# The incremental update has no sensitivities
awk '/^Done/ && !d { print "  nairnCompat 1"; d = 1 } { print }' pmma.path >compat.path
printf 'Parameter yield 30 5:100\nDataset curve compat.path truth.csv x=t_s y=seq_MPa\nJacobian sensitivity\n' >compat.fit
"$MGD" fit compat.fit >out.txt 2>&1; check "sensitivity with nairnCompat" 2 $? "incremental update" out.txt

# No convergence: exit 1, the best point's report and outputs kept
"$MGD" fit good.fit --max-iterations 1 -o nc_out >out.txt 2>&1; check "no convergence" 1 $? "did not converge" out.txt
check "no convergence: report" 0 0 "NOT converged" nc_out/report.txt
[ -s nc_out/material.mat ] && [ -s nc_out/1_truth.csv ]; check "no convergence: outputs kept" 0 $?
# Steps toward the optimum blocked by the model (a datum's x outside the run's range): not "converged" but
# exit 1 saying so (the review's case: cost 2887 reported converged where (S1 1.5, Ajc 90) gives 3e-14)
cat >blocked.fit <<EOF2
Parameter S1 1.55 1:2
Parameter Ajc 85 10:300
Dataset curve $SRC/paths/copper_uniaxial_strain_1e3.path $SRC/reference/converged/copper_uniaxial_strain_1e3.csv x=p_MPa y=seq_MPa
Jacobian fd
EOF2
# (An iteration budget well above what the stall takes: it stalls after 49 to 66 iterations depending on the
# runs' last digits, and at the default 50 a stall after 50 is reported as the budget running out.)
"$MGD" fit blocked.fit -o blocked_out --max-iterations 200 >out.txt 2>&1; check "blocked steps: no convergence" 1 $? "were blocked" out.txt

# A missing data file: exit 2 at the Dataset line of the fit file
printf 'Parameter Ajc 85 10:300\nDataset curve %s nosuch.csv x=t_s y=seq_MPa\n' "$SRC/paths/copper_uniaxial_strain_1e3.path" >nofile.fit
"$MGD" fit nofile.fit >out.txt 2>&1; check "missing data file: the fit file's line" 2 $? "nofile.fit:2: error" out.txt

# The README's worked example (README "Fitting"): its command line read from the README and run as written, in
# a folder that sees the repository's examples/, reference/, materials/ and paths/.
for d in examples reference materials paths; do ln -s "$SRC/$d" "$d"; done
cmd=$(grep -m1 '^    mgdriver fit examples/fit/' "$SRC/README.md" | sed 's/^    mgdriver //')
[ -n "$cmd" ]; check "README example: found" 0 $?
# shellcheck disable=SC2086
"$MGD" $cmd >out.txt 2>&1; check "README example: $cmd" 0 $? "converged" out.txt
if command -v gnuplot >/dev/null; then [ -s fit_plots/1_nairnmpm_head_copper_uniaxial_strain_dt1e-8.svg ]; check "README example: plot" 0 $?; fi
cp out.txt readme.txt
python3 - copper_nairnmpm_head_fit/report.txt <<'EOF' >out.txt 2>&1; check "README example: recovers 90, 292, 0.31 (3 standard errors, 2e-6)" 0 $?
import re, sys
text = open(sys.argv[1]).read()
truth = {"Ajc": 90.0, "Bjc": 292.0, "njc": 0.31}
for name, t in truth.items():
    m = re.search(r"^\s+%s\s+(\S+)\s+(\S+)" % name, text, re.M)
    v, se = float(m.group(1)), float(m.group(2))
    print(name, v, se, abs(v - t) / se)
    if not (abs(v - t) <= 3 * se and abs(v - t) <= 2e-6 * t):
        sys.exit(1)
EOF

echo "fit cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
