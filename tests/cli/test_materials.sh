#!/usr/bin/env bash
# materials/ (issue 15 item 1): every shipped material file passes `mgdriver check` when included by a
# path, and check prints K0 = rho0 C0^2 from the file's own rho and C0 (computed here with awk); the
# seed copper and PMMA files hold the seed page's blocks verbatim (the shipped seed scenes' blocks).
# Usage: test_materials.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
. "$SRC/tests/cli/harness.sh"  # scratch folder, pass/fail counters
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }

value() { awk -v k="$2" 'tolower($1) == tolower(k) { print $2; exit }' "$1"; }
n=0
for mat in "$SRC"/materials/*.mat; do
  n=$((n + 1))
  name=$(basename "$mat" .mat)
  id=$(awk -F'"' '/^Material/ { print $2; exit }' "$mat")
  [ -n "$id" ] || { bad "$name: no Material line"; continue; }
  printf 'Include "%s"\nPath "%s"\n  Temperature 300\n  Ramp 1e-5 F11 0.99\nDone\n' "$mat" "$id" >"$name.path"
  if ! "$MGD" check "$name.path" >"$name.out" 2>&1; then bad "$name: check failed:"; cat "$name.out"; continue; fi
  if grep -q "^warning" "$name.out"; then bad "$name: check warns:"; cat "$name.out"; continue; fi
  rho=$(value "$mat" rho)
  c0=$(value "$mat" C0)
  k0=$(awk '/^  K0 = rho0/ { print $(NF - 1) }' "$name.out")
  # rho g/cm3 -> kg/m3, K0 in MPa
  if awk -v r="$rho" -v c="$c0" -v k="$k0" 'BEGIN { e = r * 1000 * c * c * 1e-6; d = k - e; if (d < 0) d = -d; exit !(k > 0 && d <= 1e-5 * e) }'; then
    ok
  else
    bad "$name: K0 printed $k0 MPa, expected rho C0^2 from rho $rho, C0 $c0"
  fi
  # A short run of each material: exit 0 and a final row.
  if "$MGD" run "$name.path" -o "$name.csv" >/dev/null 2>&1 && [ "$(wc -l <"$name.csv")" -gt 2 ]; then ok; else bad "$name: run failed"; fi
done
[ "$n" -ge 9 ] && ok || bad "expected at least 9 material files, found $n"

block() { awk '/^Material/ { on = 1 } on { print } /^Done/ && on { exit }' "$1"; }
for pair in "copper:copper_uniaxial_strain_1e3" "pmma:pmma_uniaxial_strain_1e3"; do
  m=${pair%%:*}
  s=${pair#*:}
  if diff <(block "$SRC/materials/$m.mat") <(block "$SRC/paths/$s.path") >/dev/null; then ok; else bad "materials/$m.mat differs from the seed block of paths/$s.path"; fi
done

echo "materials: $pass passed, $fail failed"
[ "$fail" = 0 ]
