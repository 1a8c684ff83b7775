#!/usr/bin/env bash
# Regenerate the seed corpora of the fuzz targets from the shipped files (deterministic; the
# result is committed):
#   fuzz/corpus/fuzz_path/      every paths/*.path, a few scenes with a Table (path text, the line
#                               "%%table%%", then the CSV, the input format of fuzz_path.cpp) and a
#                               few scenes that use the grammar the shipped ones do not
#   fuzz/corpus/fuzz_material/  the Material blocks of paths/*.path (deduplicated) and a few blocks
#                               with the other hardening laws, aliases and ignored keywords
#   fuzz/corpus/fuzz_csv/       reference/**/*.csv cut to their first lines (at most 30 lines and
#                               8 KiB), each behind a flag byte (the input format of fuzz_csv.cpp),
#                               and a few pairs "A %%B%% B"
# Each file is named by the SHA-1 of its content, as libFuzzer names the inputs it adds.
set -euo pipefail
cd "$(dirname "$0")/.."
export LC_ALL=C

out=fuzz/corpus
rm -rf "$out/fuzz_path" "$out/fuzz_material" "$out/fuzz_csv"
mkdir -p "$out/fuzz_path" "$out/fuzz_material" "$out/fuzz_csv"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

add() {  # add TARGET FILE: store FILE under its SHA-1
  local sum
  sum=$(sha1sum "$2" | cut -d' ' -f1)
  cp "$2" "$out/$1/$sum"
}

head_csv() {  # head_csv CSV [LINES]: the header and first rows, at most LINES (30) lines and 8 KiB, whole lines
  awk -v max="${2:-30}" 'NR > max { exit } { n += length($0) + 1; if (n > 8192) exit; print }' "$1"
}

material_blocks() {  # each Material ... Done block of a path file, one file per block
  awk -v dir="$2" -v base="$(basename "$1" .path)" '
    tolower($1) == "material" { inblock = 1; k++; file = dir "/" base "_" k }
    inblock { print > file }
    inblock && tolower($1) == "done" { inblock = 0; close(file) }' "$1"
}

# ---------------------------------------------------------------- fuzz_material
for p in paths/*.path; do material_blocks "$p" "$tmp"; done
for f in "$tmp"/*_[0-9]*; do add fuzz_material "$f"; rm -f "$f"; done
cat > "$tmp/m1" <<'M'
Material "steel","Steel, Nonlinear","MGEOSMaterial"
  C0 4569
  S0 1.49
  gamma0 2.17
  rho 7.85
  G 81800
  Cp 477
  E 210000
  nu 0.3
  alpha 12
  TaylorQuinney 0.9
  hardening 2
  yield 350
  Khard 2.5
  nhard 0.3
  yieldMin 100
Done
M
cat > "$tmp/m2" <<'M'
Material "al","Aluminium","MGEOSMaterial"
  C0,5386
  S1,1.339
  S2	0.1
  S3 -0.01
  gamma0 1.97
  rho 2.7
  G 26000
  Cv 900
  kCond 237
  nairnCompat 1
  ArtificialVisc
  avA1 0.2
  avA2 2
  hardening "Nonlinear2"
  yield 300
  Khard 1.5
  nhard .5
Done
Material "water","Water","MGEOSMaterial"
  C0 1480
  rho 1
  G 0
  Cv 4186
Done
M
cat > "$tmp/m3" <<'M'
Material "cu","Copper","MGEOSMaterial"   # linear hardening with Khard
  C0 3933
  rho 8.96
  G 48000
  Cv 385
  hardening "Linear"
  yield 90
  Khard 2
  yieldMin 10
Done
M
for f in "$tmp"/m[0-9]; do add fuzz_material "$f"; done

# ---------------------------------------------------------------- fuzz_path
for p in paths/*.path; do add fuzz_path "$p"; done
copper=$(awk 'tolower($1) == "material" { b = 1 } b { print } b && tolower($1) == "done" { exit }' \
  paths/copper_uniaxial_strain_1e3.path)
table_scene() {  # table_scene CSV THERMAL-CLAUSE: a scene driven by the first rows of CSV
  printf '%s\n\nPath "copper"\n  Temperature 298\n  Output every\n  Table t.csv %s\n  Hold 1e-6\nDone\n%%%%table%%%%\n' \
    "$copper" "$2"
  head_csv "$1"
}
table_scene reference/converged/copper_uniaxial_strain_1e3.csv "" > "$tmp/p1"
table_scene reference/closed_form/copper_thermal_cycle_free.csv "" > "$tmp/p2"
table_scene reference/closed_form/copper_heating_energy.csv "thermal adiabatic" > "$tmp/p3"
cat > "$tmp/p4" <<P
$copper
Material "pmma","PMMA","MGEOSMaterial"
  C0 2600
  gamma0 1.82
  rho 1.18
  G 2300
  Cv 1466
  hardening "Linear"
  yield 40
  Ep 1500
Done

Path "pmma"
  Temperature 300
  Thermal isothermal
  Steps 2000
  Output times 0 1e-5 2e-5 5e-5
  Velgrad 2e-5 L11 -1e3 L12 5e2 thermal adiabatic
  Repeat 2
    Repeat 2
      Ramp 5e-6 F11 0.99 F12 0.001 syy 0 thermal heating 100
      Hold 5e-6 szz 0 thermal heatrate 1e6
    End
    Reset 1e-6
  End
  Ramp 1e-6 F12 0.01 F21 -0.01 thermal temperature 350
Done
P
cat > "$tmp/p5" <<P
$copper

Path
  Rotation 1e3 axis x
  Output rows 11
  Shock eta 0.05 rise 1e-9
  Shock stress 30000
  Ramp 1e-7 sxx 0 thermal isothermal
Done
P
cat > "$tmp/p6" <<P
$copper

Path "copper"
  Output rows 21
  Ramp 1e-6 F11 0.99
  Hold 1e-6
  Table t.csv thermal isothermal
  Ramp 1e-6 F11 1 F22 1.001
Done
%%table%%
t_s,F11,F22
0,0.99,1
1e-6,0.98,1.001
2e-6,0.99,1.001
P
for f in "$tmp"/p[0-9]; do add fuzz_path "$f"; done

# ---------------------------------------------------------------- fuzz_csv
# Flag byte (fuzz_csv.cpp): 0x00 the defaults; 0x03 text cells read as missing; 0x24 key eta and a
# per-column tolerance; 0x50 explicit columns and tolerances 0.
i=0
while IFS= read -r f; do
  i=$((i + 1))
  case $f in
    */hugoniot/*) flag='\003' ;;
    */closed_form/copper_isentrope.csv | */closed_form/copper_hugoniot_hydrodynamic.csv) flag='\044' ;;
    *) if [ $((i % 2)) -eq 0 ]; then flag='\000'; else flag='\120'; fi ;;
  esac
  { printf "$flag"; head_csv "$f"; } > "$tmp/c$i"
  add fuzz_csv "$tmp/c$i"
done < <(find reference -name '*.csv' | sort)
pair() {  # pair FLAG A B: table A against reference B (B's first N lines)
  { printf "$1"; head_csv "$2"; printf '%%%%B%%%%\n'; head_csv "$3" "$4"; } > "$tmp/pair"
  add fuzz_csv "$tmp/pair"
}
pair '\000' reference/converged/copper_uniaxial_strain_1e3.csv reference/converged/copper_uniaxial_strain_1e5.csv 12
pair '\220' reference/closed_form/copper_thermal_cycle_free.csv reference/closed_form/copper_thermal_cycle_free.csv 20
pair '\040' reference/converged/copper_hugoniot.csv reference/converged/copper_shock_release.csv 30

du -sh "$out"
for t in fuzz_path fuzz_material fuzz_csv; do echo "$t: $(ls "$out/$t" | wc -l) seeds"; done
