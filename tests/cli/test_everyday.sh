#!/usr/bin/env bash
# Everyday use (issue 15 items 1-4, 6): Include and MGD_MATERIAL_PATH with include-chain errors, Ramp by
# a rate and Velgrad until a target, the friction points a new user met, domain warnings, sweeps of
# shocks and the sweep overlay plot.  Expected values are computed here from the inputs (awk), not
# taken from mgdriver.
# Usage: test_everyday.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
. "$SRC/tests/cli/harness.sh"  # scratch folder, pass/fail counters, check NAME WANT GOT [PATTERN FILE]
lacks() {  # lacks NAME pattern file
  if grep -q -- "$2" "$3"; then echo "FAIL: $1: output has '$2':"; cat "$3"; fail=$((fail + 1)); else pass=$((pass + 1)); fi
}
near() {  # near NAME a b reltol
  if awk -v a="$2" -v b="$3" -v r="$4" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(a != "" && d <= r * s) }'; then
    pass=$((pass + 1))
  else
    echo "FAIL: $1: $2, expected $3 (within $4)"; fail=$((fail + 1))
  fi
}
col() { awk -F, -v name="$2" -v row="$3" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i } NR == row + 1 { print $c }' "$1"; }
last() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i } NR > 1 { v = $c } END { print v }' "$1"; }

# ---- Include (item 1)
mkdir -p scenes lib
cat >scenes/inc.path <<P
# the seed copper from the library, relative to this file
Include "../lib/cu.mat"
Path "copper"
  Output rows 11
  Ramp 1e-4 F11 0.9
Done
P
cp "$SRC/materials/copper.mat" lib/cu.mat
"$MGD" run scenes/inc.path -o inc.csv >out.txt 2>&1; check "Include relative to the including file" 0 $?
# The same material written inline gives the same CSV, byte for byte.
{ awk '/^Material/,/^Done/' "$SRC/materials/copper.mat"; printf 'Path "copper"\n  Output rows 11\n  Ramp 1e-4 F11 0.9\nDone\n'; } >inline.path
"$MGD" run inline.path -o inline.csv >out.txt 2>&1; check "inline copy" 0 $?
cmp -s inc.csv inline.csv; check "Include = the block inline" 0 $?
grep -q '"includes": \[{"file": "scenes/../lib/cu.mat"' inc.provenance.json; check "provenance lists the included file" 0 $?
# MGD_MATERIAL_PATH: a folder searched after the including file's own.
printf 'Include "copper.mat"\nPath "copper"\n  Output rows 11\n  Ramp 1e-4 F11 0.9\nDone\n' >envinc.path
MGD_MATERIAL_PATH=/nonexistent:"$SRC/materials" "$MGD" run envinc.path -o envinc.csv >out.txt 2>&1
check "MGD_MATERIAL_PATH" 0 $?
cmp -s envinc.csv inline.csv; check "MGD_MATERIAL_PATH = inline" 0 $?
env -u MGD_MATERIAL_PATH "$MGD" check envinc.path >out.txt 2>&1
check "missing include: exit 2, file:line" 2 $? "envinc.path:1: error: 'Include': cannot find 'copper.mat'" out.txt
check "missing include: says MGD_MATERIAL_PATH is unset" 2 2 "MGD_MATERIAL_PATH is not set" out.txt
# A missing file two levels down names the whole chain.
printf 'Include "mid.mat"\n' >lib/top.mat
printf '# mid\nInclude "nothere.mat"\n' >lib/mid.mat
printf 'Include "lib/top.mat"\nPath\n  Ramp 1e-4 F11 0.9\nDone\n' >chain.path
"$MGD" check chain.path >out.txt 2>&1
check "nested missing include" 2 $? "lib/mid.mat:2: error: 'Include': cannot find 'nothere.mat'" out.txt
check "nested missing include: the chain" 2 2 "include chain: chain.path:1 includes 'lib/top.mat', lib/top.mat:1 includes 'mid.mat', lib/mid.mat:2 includes 'nothere.mat'" out.txt
# A loop.
printf 'Include "b.mat"\n' >lib/a.mat
printf 'Include "a.mat"\n' >lib/b.mat
printf 'Include "lib/a.mat"\nPath\n  Ramp 1e-4 F11 0.9\nDone\n' >loop.path
"$MGD" check loop.path >out.txt 2>&1
check "include loop" 2 $? "include loop: loop.path:1 includes 'lib/a.mat', lib/a.mat:1 includes 'b.mat', lib/b.mat:1 includes 'a.mat'" out.txt
# An error inside an included file: its own file:line and how it was reached.
sed 's/njc .31/njc nope/' "$SRC/materials/copper.mat" >lib/badcu.mat
printf 'Include "lib/badcu.mat"\nPath\n  Ramp 1e-4 F11 0.9\nDone\n' >badinc.path
line=$(grep -n "njc nope" lib/badcu.mat | cut -d: -f1)
"$MGD" check badinc.path >out.txt 2>&1
check "error inside an included file" 2 $? "lib/badcu.mat:$line: error: 'njc'" out.txt
check "error inside an included file: chain" 2 2 "include chain: badinc.path:1 includes 'lib/badcu.mat'" out.txt

# ---- Rates (item 2): durations computed here from the targets.
mat=$(awk '/^Material/,/^Done/' "$SRC/materials/copper.mat")
rate_case() {  # rate_case NAME SEGMENT-LINES EXPECTED_END_TIME
  { echo "$mat"; printf 'Path "copper"\n  Output rows 11\n%b\nDone\n' "$2"; } >rate.path
  "$MGD" run rate.path -o rate.csv >out.txt 2>&1; check "$1: runs" 0 $?
  near "$1: end time" "$(last rate.csv t_s)" "$3" 1e-12
}
rate_case "Ramp rate (true)" '  Ramp rate 1e4 F11 0.8' "$(awk 'BEGIN { printf "%.17g", log(1 / 0.8) / 1e4 }')"
rate_case "Ramp erate (engineering)" '  Ramp erate 1e4 F11 0.8' "$(awk 'BEGIN { printf "%.17g", 0.2 / 1e4 }')"
rate_case "Ramp rate from a ramped start" '  Ramp 1e-5 F11 0.9\n  Ramp rate 1e4 F11 0.8' \
  "$(awk 'BEGIN { printf "%.17g", 1e-5 + log(0.9 / 0.8) / 1e4 }')"
rate_case "Ramp rate, two targets: the larger strain sets it" '  Ramp rate 1e3 F11 0.9 F22 1.05' \
  "$(awk 'BEGIN { printf "%.17g", log(1 / 0.9) / 1e3 }')"
rate_case "Ramp rate on a shear component (rate = dF12/dt)" '  Ramp rate 1e3 F12 0.5' "5e-4"
rate_case "Velgrad until (true strain rate L11)" '  Velgrad until F11 0.8 L11 -1e4' "$(awk 'BEGIN { printf "%.17g", log(1 / 0.8) / 1e4 }')"
near "Velgrad until: F11 reaches the target" "$(last rate.csv F11)" 0.8 1e-12
rate_case "Velgrad until in shear (F12 = L12 t)" '  Velgrad until F12 2 L12 1e3' "2e-3"
{ echo "$mat"; printf 'Path "copper"\n  Ramp 1e-5 F11 0.9 syy 0 szz 0\n  Ramp rate 1e4 F22 1.1\nDone\n'; } >rate.path
"$MGD" check rate.path >out.txt 2>&1
check "rate after stress control: exit 2" 2 $? "rate.path:[0-9]*: error: 'Ramp': 'rate' needs F22 at the segment's start" out.txt
{ echo "$mat"; printf 'Path "copper"\n  Velgrad until F11 0.8 L11 1e4\nDone\n'; } >rate.path
"$MGD" check rate.path >out.txt 2>&1; check "Velgrad until the wrong way: exit 2" 2 $? "away from" out.txt

# ---- Friction points (item 3)
P=$SRC/paths/pmma_uniaxial_strain_1e3.path
sed 's/hardening "JohnsonCook"/hardening "SGCL"/' "$SRC/paths/copper_uniaxial_strain_1e3.path" >sgcl.path
"$MGD" check sgcl.path >out.txt 2>&1
check "hardening SGCL: every law listed" 2 $? "Linear (1), Nonlinear (2), JohnsonCook (3), SCGL (4), SL (5) or Nonlinear2 (6) (did you mean 'SCGL'?)" out.txt
"$MGD" run "$P" --integrator rk4 >out.txt 2>&1
check "--integrator rk4 lists the valid names" 2 $? "expected one of incremental, cvode-bdf, cvode-adams, arkode-erk, arkode-dirk" out.txt
"$MGD" run "$P" --columns sxx,p -o c.csv >out.txt 2>&1; check "--columns sxx suggests sxx_MPa" 2 $? "did you mean 'sxx_MPa'" out.txt
"$MGD" runn x >out.txt 2>&1; check "runn: unknown subcommand" 2 $? "unknown subcommand 'runn' (did you mean 'run'?)" out.txt
"$MGD" run "$SRC/paths" >out.txt 2>&1; check "a folder as the path file" 2 $? "is a folder; expected a file" out.txt
"$MGD" run "$P" --steps 100 --integrator cvode-bdf -o s.csv >out.txt 2>&1
check "--steps with cvode-bdf is an error" 2 $? "'--steps': sets the step count of --integrator incremental" out.txt
"$MGD" run "$P" --steps 100 -o s.csv >out.txt 2>&1; check "--steps alone: incremental" 0 $? "mgdriver [0-9.]*: incremental," out.txt
"$MGD" sweep "$P" --sample lhs --count 3 --param S1=1.2:1.6:5 -o l.csv >out.txt 2>&1
check "lhs with a COUNT is an error" 2 $? "drop ':5'" out.txt
"$MGD" sweep "$P" --sample lhs --count 3 --param S1=1.2,1.4,1.6 -o l.csv >out.txt 2>&1
check "lhs with a value list is an error" 2 $? "cannot be Latin-hypercube sampled" out.txt
"$MGD" sweep "$P" --count 3 --param S1=1.2,1.4 -o l.csv >out.txt 2>&1; check "--count without lhs" 2 $? "goes with --sample lhs" out.txt
"$MGD" sweep "$P" --sample lhs --count 3 --param S1=1.2:1.6 --jobs 1 -o l.csv >out.txt 2>&1; check "lhs NAME=LO:HI" 0 $?
awk -F, 'NR > 1 { if (!($2 >= 1.2 && $2 <= 1.6)) bad = 1; n++ } END { exit !(n == 3 && !bad) }' l.csv; check "lhs: 3 members within the range" 0 $?
"$MGD" sweep "$P" --param S1=1.3:1.4:6 --jobs 1 -o g.csv --each each >out.txt 2>err.txt; check "grid sweep" 0 $?
[ "$(cut -d, -f2 g.csv | tr '\n' ' ')" = "S1 1.3 1.32 1.34 1.36 1.38 1.4 " ]; check "grid values printed as written (1.34, not 1.3400000000000001)" 0 $?
lacks "progress to a file: no carriage returns" $'\r' err.txt
check "progress to a file: whole lines" 0 0 "^sweep: 6/6 members done$" err.txt
[ "$(sed -n 4p each/members.csv)" = "2,member_000002.csv,ok,1.34" ]; check "--each writes members.csv (member, file, values)" 0 $?
if command -v gnuplot >/dev/null; then
  "$MGD" plot "$SRC/reference/converged/pmma_uniaxial_strain_1e3.csv" "$SRC/reference/converged/pmma_uniaxial_strain_1e3.csv" \
    --x F11 --y sxx_MPa -o xy.svg >out.txt 2>&1; check "plot --x --y with a reference" 0 $?
  grep -q "title 'reference: pmma_uniaxial_strain_1e3'" xy.gp && grep -q "title 'run: pmma_uniaxial_strain_1e3'" xy.gp
  check "plot --x --y: the two legend entries differ" 0 $?
  # Item 6: a sweep's members overlaid, the legend giving the swept values.
  "$MGD" plot each --preset stress-strain -o sweep.svg >out.txt 2>&1; check "plot DIR (sweep overlay)" 0 $?
  [ -s sweep.svg ] && [ "$(grep -c "title 'S1=" sweep.gp)" = 6 ] && grep -q "title 'S1=1.34'" sweep.gp
  check "sweep overlay: one series per member, titled by its value" 0 $?
fi
"$MGD" plot nothere.csv >out.txt 2>&1; check "plot a missing file: exit 2" 2 $? "nothere.csv" out.txt
"$MGD" plot "$SRC/paths" >out.txt 2>&1; check "plot a folder without members.csv: exit 2" 2 $? "holds no members.csv" out.txt
printf 't_s,sxx_MPa\n0,0\n1,0\n' >zero.csv
printf 't_s,sxx_MPa\n0,0\n1,1e-3\n' >tiny.csv
# max|b| = 0: the scaled figure is max|a - b| itself (1e-3 MPa > atol 1e-4 MPa fails), never a ratio to 0.
"$MGD" compare tiny.csv zero.csv >out.txt 2>&1; check "compare against a zero column" 1 $? "scaled 0.001 " out.txt
lacks "compare against a zero column: no huge relative figure" "e+[0-9][0-9]" out.txt

# plastic_steps of a SUNDIALS run that yields: counted (it was 0).
"$MGD" run "$SRC/paths/copper_uniaxial_strain_1e3.path" -o ps.csv >out.txt 2>&1
grep -q '"plastic_steps": [1-9]' ps.provenance.json; check "provenance plastic_steps > 0 for cvode-bdf" 0 $?

# ---- Domain warnings (item 4): warnings, exit 0, in the summary and the provenance.
dom() {  # dom NAME SEGMENT-LINES PATTERN
  { echo "$mat"; printf 'Path "copper"\n  Output rows 101\n%b\nDone\n' "$2"; } >dom.path
  "$MGD" run dom.path -o dom.csv >out.txt 2>&1; check "$1: exit 0 and the summary" 0 $? "warning: .*$3" out.txt
  grep -q "domain: .*$3" dom.provenance.json; check "$1: in the provenance" 0 $?
}
# eta_max = 1/S1 = 0.6667; F11 = 0.38 is eta 0.62 >= 0.9 eta_max = 0.6: first row past it at eta >= 0.6,
# t = 1e-4 (0.6 / 0.62) -> the row at t = 9.7e-5 (rows every 1e-6 s).
dom "compression limit" '  Ramp 1e-4 F11 0.38' "at t = 9.7e-05 s eta = 0.6.* within 10 % of the compression limit"
# Prescribed T: 298 -> 1500 K over 1e-3 s passes Tmjc = 1356 K at t = 1e-3 (1058/1202) = 8.802e-4 s: the
# first output row past it is t = 8.9e-4 s.
dom "melt" '  Hold 1e-3 thermal temperature 1500' "at t = 0.00089 s T = .* past the melt temperature Tm = 1356"
# A stress target beyond the fit: `check` says so before any run (and exits 0: a warning).
{ echo "$mat"; printf 'Path "copper"\n  Ramp 1e-5 F11 0.99 syy -1e12\nDone\n'; } >far.path
"$MGD" check far.path >out.txt 2>&1
check "stress target beyond the fit (check)" 0 $? "warning: far.path:[0-9]*: domain: the stress target syy = -1e+12 MPa is beyond what the EOS fit can mean" out.txt
# A shock to up = 4500 m/s > C0: p = rho0 (C0 + S1 up) up = 430 GPa > p_fit (hydrodynamic estimate).
dom "shock beyond the fit" '  Shock up 4500' "MPa is beyond what the EOS fit can mean: p > p_fit"
# p_fit = rho0 C0^2 (1 + S1) = 8960 * 3933^2 * 2.5 Pa = 346490 MPa (computed here).
pfit=$(awk 'BEGIN { printf "%.4g", 8960 * 3933 * 3933 * 2.5 * 1e-6 }')
check "the fit rule's number" 0 0 "p_fit = rho0 C0^2 (1 + S1) = $pfit MPa" out.txt
# F11 = 1.02: p = -rho0 C0^2 0.02 (plus gamma0 U) ~ -2.8 GPa < -K0/100 = -1386 MPa.
dom "tension" '  Ramp 1e-4 F11 1.02' "below -K0/100 = -1386 MPa"
{ echo "$mat"; printf 'Path "copper"\n  Ramp 1e-4 F11 0.95\nDone\n'; } >quiet.path
"$MGD" run quiet.path -o quiet.csv >out.txt 2>&1; check "an ordinary run" 0 $?
lacks "an ordinary run has no domain warning" "domain:" out.txt

# ---- Sweeps of shocks (item 6): Us_m_s_K, up_m_s_K per shock, equal to the member CSV's shock rows.
{ echo "$mat"; printf 'Path "copper"\n  Shock up 500\n  Reset 1e-8\n  Shock up 1000\nDone\n'; } >shocks.path
"$MGD" sweep shocks.path --param gamma0=1.9,2.0 --jobs 1 -o shocks.csv --each shockeach >out.txt 2>&1
check "sweep of shocks" 0 $?
head -1 shocks.csv | grep -q ",final_alpha,Us_m_s_1,up_m_s_1,Us_m_s_2,up_m_s_2,wall_s$"; check "shock columns in the header" 0 $?
near "up_m_s_1 is the shock's target" "$(col shocks.csv up_m_s_1 1)" 500 1e-12
near "up_m_s_2 is the second shock's target" "$(col shocks.csv up_m_s_2 2)" 1000 1e-12
# (up 500 m/s splits into an elastic precursor row and the plastic wave's row: the second shock row is the wave)
us_csv=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "Us_m_s") c = i } NR > 1 && $c != "" && ++n == 2 { print $c; exit }' shockeach/member_000000.csv)
[ -n "$us_csv" ] && [ "$(col shocks.csv Us_m_s_1 1)" = "$us_csv" ]; check "Us_m_s_1 = the member CSV's shock row" 0 $?
# Us near the seed's linear fit C0 + S1 up (strength adds a few per cent at 500 m/s).
near "Us_m_s_1 near C0 + S1 up" "$(col shocks.csv Us_m_s_1 1)" "$(awk 'BEGIN { print 3933 + 1.5 * 500 }')" 0.03

echo "everyday: $pass passed, $fail failed"
[ "$fail" = 0 ]
