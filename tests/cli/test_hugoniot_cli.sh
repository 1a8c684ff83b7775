#!/usr/bin/env bash
# Command line of `mgdriver hugoniot` (issue 16): every option, exit codes 0 / 1 / 2.  The physics of the
# numbers is checked against independent solves by tests/validation/hugoniot_physics.py; here each option
# must do what it says.   Usage: test_hugoniot_cli.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
. "$SRC/tests/cli/harness.sh"
col() {  # col FILE NAME ROW: the value of column NAME in data row ROW (1-based)
  awk -F, -v n="$2" -v r="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i } NR == r + 1 { print $c }' "$1"
}
# Two materials: the seed copper and the same copper without strength.
sed -n '/^Material/,/^Done/p' "$SRC/paths/copper_hugoniot.path" >cu.mat
sed 's/"copper","Copper"/"soft","Soft copper"/; s/^  G 48000/  G 0/; /hardening/,/^  mjc/d' cu.mat >soft.mat
cat cu.mat soft.mat >two.mat

"$MGD" hugoniot --help >out.txt 2>&1; check "--help" 0 $? "strengthless" out.txt
"$MGD" hugoniot cu.mat --up 200:1000:3 -o h.csv >out.txt 2>&1; check "--up" 0 $? "3 points" out.txt
[ "$(wc -l <h.csv)" = 4 ]; check "--up: 3 rows" 0 $?
[ "$(col h.csv split 1)" = 1 ] && [ "$(col h.csv split 3)" = 0 ] && [ -n "$(col h.csv Us_precursor_m_s 1)" ] \
  && [ -z "$(col h.csv Us_precursor_m_s 3)" ]; check "split at 200, one wave at 1000 m/s" 0 $?
"$MGD" hugoniot cu.mat --up 200:1000:3 --single -o s.csv >out.txt 2>&1; check "--single" 0 $? "0 split" out.txt
[ "$(col s.csv split 1)" = 0 ] && [ "$(col s.csv Us_m_s 3)" = "$(col h.csv Us_m_s 3)" ]; check "--single: one jump, same above overdrive" 0 $?
awk -F, 'NR > 1 && $7 == 1 { n++ } END { exit n == 0 ? 0 : 1 }' s.csv; check "--single: no split row" 0 $?
# --stress: sigma_L lands on the target; --eta: eta does
"$MGD" hugoniot cu.mat --stress 10000:40000:2 -o st.csv >out.txt 2>&1; check "--stress" 0 $?
python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if abs(a - 1e4) < 1e-6 and abs(b - 4e4) < 1e-6 else 1)" \
  "$(col st.csv sigL_MPa 1)" "$(col st.csv sigL_MPa 2)"; check "--stress: sigL_MPa = targets" 0 $?
"$MGD" hugoniot cu.mat --eta 0.05:0.2:2 -o et.csv >out.txt 2>&1; check "--eta" 0 $?
python3 -c "import sys; sys.exit(0 if abs(float(sys.argv[1]) - 0.2) < 1e-12 else 1)" "$(col et.csv eta 2)"; check "--eta: eta = target" 0 $?
# --strengthless: Us = C0 + S1 up (seed copper: 3933 + 1.5 up)
"$MGD" hugoniot cu.mat --up 1000:1000:1 --strengthless -o hy.csv >out.txt 2>&1; check "--strengthless" 0 $? "strengthless" out.txt
python3 -c "import sys; sys.exit(0 if abs(float(sys.argv[1]) - 5433) < 1e-6 else 1)" "$(col hy.csv Us_m_s 1)"; check "--strengthless: Us = C0 + S1 up" 0 $?
# --release, --reshock: their columns, and a reshock above the shock
"$MGD" hugoniot cu.mat --up 1000:1000:1 --release --reshock 1.5 -o rr.csv >out.txt 2>&1; check "--release --reshock" 0 $?
python3 -c "import sys; r, u, s, s1 = map(float, sys.argv[1:]); sys.exit(0 if 0.98 < r < 1.02 and abs(u - 1500) < 1e-6 and s > s1 else 1)" \
  "$(col rr.csv ufs_over_2up 1)" "$(col rr.csv reshock_up_m_s 1)" "$(col rr.csv reshock_sigL_MPa 1)" "$(col rr.csv sigL_MPa 1)"
check "--release: u_fs ~ 2 up; --reshock 1.5: up 1500 and a higher stress" 0 $?
# --rise: rate-dependent Johnson-Cook: a 100x longer rise lowers the flow stress behind the shock
"$MGD" hugoniot cu.mat --up 1000:1000:1 --rise 1e-7 -o slow.csv >out.txt 2>&1; check "--rise" 0 $?
python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if a < b else 1)" "$(col slow.csv sigL_MPa 1)" "$(col h.csv sigL_MPa 3)"
check "--rise 1e-7: lower sigma_L than 1e-9 (rate term)" 0 $?
# Two waves where the wave behind the HEL is slower than the precursor (not wherever sigma_L > HEL):
# elastic-perfectly plastic copper splits at every point above the HEL; the seed copper (JC n = 0.31,
# rate term at the 1 ns rise) keeps one wave above it up to ~6 m/s, each faster than the precursor.
sed 's/"copper","Copper"/"pp","Perfectly plastic"/; /hardening/,/^  mjc/d' cu.mat >pp.mat
printf '  hardening "Linear"\n  yield 90\n  Ep 0\nDone\n' >>pp.mat && sed -i '0,/^Done/{/^Done/d}' pp.mat
"$MGD" hugoniot pp.mat --up 4.3:5:8 -o pp.csv >out.txt 2>&1; check "perfectly plastic near the HEL" 0 $? "6 split" out.txt
awk -F, 'NR > 1 { above = $9 > 190.3; if (above != ($7 == 1)) bad++ } END { exit bad ? 1 : 0 }' pp.csv
check "perfectly plastic: split exactly where sigL > HEL" 0 $?
"$MGD" hugoniot cu.mat --up 3:8:11 -o hel.csv >out.txt 2>&1; check "seed copper near the HEL" 0 $?
awk -F, 'NR > 1 && $7 == 1 { hel = $6; us = $4 } NR > 1 { s[NR] = $7; l[NR] = $9; u[NR] = $3 }
  END { for (i in s) if (s[i] == 0 && l[i] > hel) { n++; if (!(u[i] > us)) bad++ }; exit (n >= 3 && !bad) ? 0 : 1 }' hel.csv
check "seed copper: single waves above the HEL are faster than the precursor" 0 $?
# --jobs: the same table on 1 or 2 threads
"$MGD" hugoniot cu.mat --up 200:1000:2 --jobs 1 -o j1.csv >/dev/null 2>&1 && "$MGD" hugoniot cu.mat --up 200:1000:2 --jobs 2 -o j2.csv >/dev/null 2>&1
cmp -s j1.csv j2.csv; check "--jobs 1 and 2 give the same table" 0 $?
# --material picks one of several; a path file works too (its material)
"$MGD" hugoniot two.mat --material soft --up 1000:1000:1 -o m.csv >out.txt 2>&1; check "--material" 0 $? "'soft'" out.txt
cmp -s <(cut -d, -f2,3 m.csv) <(cut -d, -f2,3 hy.csv); check "--material soft = --strengthless copper" 0 $?
"$MGD" hugoniot two.mat --up 1000:1000:1 -o m.csv >out.txt 2>&1; check "two materials without --material" 2 $?
"$MGD" hugoniot "$SRC/paths/copper_shock_release.path" --up 1000:1000:1 -o p.csv >out.txt 2>&1; check "a path file" 0 $?
# --integrator
"$MGD" hugoniot cu.mat --up 1000:1000:1 --integrator incremental -o inc.csv >out.txt 2>&1; check "--integrator incremental" 0 $?
python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(0 if abs(a - b) < 1e-3 * b else 1)" "$(col inc.csv Us_m_s 1)" "$(col h.csv Us_m_s 3)"
check "--integrator incremental: Us within 1e-3" 0 $?
"$MGD" hugoniot cu.mat --up 1000:1000:1 --integrator nope -o x.csv >out.txt 2>&1; check "unknown integrator" 2 $? "nope" out.txt
# --data: Marsh format and a plain CSV give the same residuals
"$MGD" hugoniot cu.mat --up 200:3000:3 --data "$SRC/reference/hugoniot/copper_marsh1980.csv" -o d.csv >out.txt 2>&1
check "--data (Marsh format)" 0 $? "rms .* m/s, mean" out.txt
grep -o 'rms [0-9.]* m/s, mean [-0-9.]* m/s' out.txt >marsh.txt
awk -F, 'NR == 1 { print "up_m_s,Us_m_s" } NR > 1 { print $3 * 1000 "," $2 * 1000 }' "$SRC/reference/hugoniot/copper_marsh1980.csv" >plain.csv
"$MGD" hugoniot cu.mat --up 200:3000:3 --data plain.csv -o d.csv >out.txt 2>&1; check "--data (plain CSV)" 0 $?
grep -o 'rms [0-9.]* m/s, mean [-0-9.]* m/s' out.txt | cmp -s - marsh.txt; check "--data: plain = Marsh format" 0 $?
printf 'a,b\n1,2\n3,4\n5,6\n' >bad.csv
"$MGD" hugoniot cu.mat --up 200:300:2 --data bad.csv -o x.csv >out.txt 2>&1; check "--data without Us/up columns" 2 $? "bad.csv:1" out.txt
# bad input: exit 2 with the option named
"$MGD" hugoniot cu.mat -o x.csv >out.txt 2>&1; check "no --up/--stress/--eta" 2 $? "exactly one" out.txt
"$MGD" hugoniot cu.mat --up 1:2:3 --eta 0.1:0.2:2 -o x.csv >out.txt 2>&1; check "two ranges" 2 $? "exactly one" out.txt
"$MGD" hugoniot cu.mat --up 500:200:3 -o x.csv >out.txt 2>&1; check "--up B < A" 2 $? "\-\-up" out.txt
"$MGD" hugoniot cu.mat --up 200:500 -o x.csv >out.txt 2>&1; check "--up without N" 2 $? "A:B:N" out.txt
"$MGD" hugoniot cu.mat --up 200:500:x -o x.csv >out.txt 2>&1; check "--up non-numeric N" 2 $? "A:B:N" out.txt
"$MGD" hugoniot cu.mat --eta 0.5:1.5:2 -o x.csv >out.txt 2>&1; check "--eta >= 1" 2 $? "eta" out.txt
"$MGD" hugoniot cu.mat --up 200:500:2 --reshock 0.5 -o x.csv >out.txt 2>&1; check "--reshock <= 1" 2 $? "reshock" out.txt
"$MGD" hugoniot cu.mat --up 200:500:2 --rise 0 -o x.csv >out.txt 2>&1; check "--rise 0" 2 $? "expected a number > 0, got '0'" out.txt
! grep -q 1797693 out.txt; check "--rise 0: no DBL_MAX in the message" 0 $?
# the targets are written as typed (the shock solve reaches them to ~1e-14: 600.00000000001 before)
"$MGD" hugoniot cu.mat --up 100:1000:10 -o echo.csv >/dev/null 2>&1; check "--up 100:1000:10" 0 $?
[ "$(cut -d, -f2 echo.csv | tr '\n' ' ')" = "up_m_s 100 200 300 400 500 600 700 800 900 1000 " ]; check "--up: up_m_s echoed exactly" 0 $?
"$MGD" hugoniot missing.mat --up 200:500:2 -o x.csv >out.txt 2>&1; check "missing file" 2 $? "missing.mat" out.txt
printf 'Material "x","X","MGEOSMaterial"\n  rho 8\n  C0 -1\n  G 100\n  Cv 400\nDone\n' >badmat.mat
"$MGD" hugoniot badmat.mat --up 200:500:2 -o x.csv >out.txt 2>&1; check "bad material names file:line" 2 $? "badmat.mat:3" out.txt
# a point beyond the compression limit fails: exit 1, its row says failed, the others are there
"$MGD" hugoniot cu.mat --eta 0.1:0.7:2 -o f.csv >out.txt 2>&1; check "a failed point" 1 $? "1 failed" out.txt
[ "$(col f.csv status 1)" = ok ] && [ "$(col f.csv status 2)" = failed ]; check "failed row marked" 0 $?
# Path Shock: the single switch and its misspelling
printf '%s\nPath\n  Output rows 2\n  Shock up 300 singel\nDone\n' "$(cat cu.mat)" >typo.path
"$MGD" run typo.path -o x.csv >out.txt 2>&1; check "Shock ... singel" 2 $? "typo.path:.*single" out.txt
printf '%s\nPath\n  Output rows 2\n  Shock up 300 single\nDone\n' "$(cat cu.mat)" >one.path
"$MGD" run one.path -o one.csv >/dev/null 2>&1; check "Shock ... single" 0 $?
[ "$(grep -c '^[^,]*,.*,[0-9.e+-]*,[0-9.e+-]*$' one.csv)" -ge 1 ] && [ "$(awk -F, 'NR > 1 && $27 != ""' one.csv | wc -l)" = 1 ]
check "Shock single: one shock row" 0 $?
sed 's/ single$//' one.path >two.path
"$MGD" run two.path -o two.csv >/dev/null 2>&1; check "Shock (split)" 0 $?
[ "$(awk -F, 'NR > 1 && $27 != ""' two.csv | wc -l)" = 2 ] && grep -q "shock split" two.provenance.json; check "split: two shock rows, provenance says split" 0 $?
"$MGD" verify two.path two.csv >out.txt 2>&1; check "verify a split run" 0 $?

echo "hugoniot cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
