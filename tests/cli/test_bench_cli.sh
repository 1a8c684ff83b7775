#!/usr/bin/env bash
# `mgdriver bench` as a user meets it (issue 15 item 3): `--quick` runs the work-precision bench with a
# progress line per scene and setting, says which integrator was not run where (--quick) apart from
# where one does not reach 1e-6, and writes its CSV; `--sweep -o FILE` writes the sweep timings
# (here its --quick smoke form: 16, 4 and 9 members).  The bench's own numbers are its business: this
# checks the messages and files.   Usage: test_bench_cli.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
SRC=$2
. "$SRC/tests/cli/harness.sh"

"$MGD" bench --quick --paths "$SRC/paths" -o b.csv >out.txt 2>err.txt; check "bench --quick" 0 $?
cat err.txt >>out.txt
grep -q "^bench: copper_uniaxial_strain_1e3: incremental 1000 (1/" err.txt; check "progress: first setting of the first scene" 0 $?
grep -q "^bench: copper_shock_release: cvode-bdf 1e-08 (" err.txt; check "progress inside the shock scene" 0 $?
grep -q "arkode-dirk: .*not run on copper_shock_release (--quick);" out.txt; check "not run (--quick) said apart" 0 $?
! grep -Eq "arkode-dirk: .*does not reach error 1e-6 at rtol [^;]* on [^;]*copper_shock_release" out.txt
check "'does not reach' never stands for 'not run'" 0 $?
grep -Eq "skip rules: [0-9.e+-]+ ms, --no-skip [0-9.e+-]+ ms: [0-9.e+-]+x (faster|slower) with the skip rules" out.txt
check "skip rules line gives both times and says faster or slower" 0 $?
[ "$(head -1 b.csv)" = "scene,integrator,setting,error,wall_s,steps,rhs_evals" ] && [ "$(wc -l <b.csv)" -gt 30 ]
check "bench CSV written" 0 $?

"$MGD" bench --sweep --quick --paths "$SRC/paths" -o s.csv >out.txt 2>err.txt; check "bench --sweep --quick -o" 0 $?
grep -c "^bench --sweep: " err.txt | grep -qx 4; check "sweep bench: a progress line per timed sweep" 0 $?
[ "$(head -1 s.csv)" = "members,jobs,repeats,median_wall_s" ]; check "sweep CSV header" 0 $?
[ "$(cut -d, -f1,2,3 s.csv | tail -n +2 | tr '\n' ' ')" = "16,1,1 16,2,1 4,2,1 9,2,1 " ]; check "sweep CSV rows" 0 $?
grep -q "wrote s.csv" out.txt; check "says where it wrote" 0 $?

echo "bench cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
