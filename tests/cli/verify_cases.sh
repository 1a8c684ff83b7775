#!/usr/bin/env bash
# mgdriver verify on the reviewers' cases in tests/verify_cases (README.md there: where each file comes
# from).  Each line of cases.txt:  EXPECTED_EXIT PATHFILE CSV [CHECK STATUS]  (paths relative to that
# folder; STATUS PASS, FAIL, COARSE, or PARTIAL: a pass that names rows too coarse to check).   Usage: verify_cases.sh MGDRIVER SOURCE_DIR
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
  # PARTIAL: passes on the rows it checks and says which it could not (rows too coarse)
  line=$(grep "^$check " <<<"$out")
  if [ "$status" = PARTIAL ]; then
    ok=$(grep -c " PASS " <<<"$line")$(grep -A3 "^$check " <<<"$out" | grep -c "not checked: ")
    [ "$ok" = 11 ] || { echo "FAIL: $csv: '$check' is not a pass with rows not checked:"; echo "$out"; fail=$((fail + 1)); continue; }
  elif [ -n "$check" ] && ! grep -q " $status " <<<"$line"; then
    echo "FAIL: $csv: '$check' is not $status:"; echo "$out"; fail=$((fail + 1)); continue
  fi
  pass=$((pass + 1))
done <"$DIR/cases.txt"
echo "verify_cases: $pass passed, $fail failed"
[ "$fail" = 0 ] && [ "$pass" -gt 0 ]
