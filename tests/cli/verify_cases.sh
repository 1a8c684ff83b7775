#!/usr/bin/env bash
# mgdriver verify on the reviewers' cases in tests/verify_cases (README.md there: where each file comes
# from).  Each line of cases.txt:  EXPECTED_EXIT PATHFILE CSV [CHECK STATUS]  (paths relative to that
# folder; STATUS PASS, FAIL or NOCHECK: the check's line must say so).   Usage: verify_cases.sh MGDRIVER SOURCE_DIR
set -u
MGD=$1
DIR=$2/tests/verify_cases
pass=0
fail=0
while read -r want path csv check status; do
  case "$want" in ''|'#'*) continue ;; esac
  out=$("$MGD" verify "$DIR/$path" "$DIR/$csv" 2>&1)
  got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: $csv: exit $got, expected $want"; echo "$out"; fail=$((fail + 1)); continue
  fi
  if [ -n "$check" ] && ! grep -q "^$check .* $status " <<<"$out"; then
    echo "FAIL: $csv: '$check' is not $status:"; echo "$out"; fail=$((fail + 1)); continue
  fi
  pass=$((pass + 1))
done <"$DIR/cases.txt"
echo "verify_cases: $pass passed, $fail failed"
[ "$fail" = 0 ] && [ "$pass" -gt 0 ]
