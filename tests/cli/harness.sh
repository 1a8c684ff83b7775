# Shared by the command-line test scripts (sourced): a scratch folder, and check NAME WANT GOT [PATTERN FILE]
# counting passes and failures (a failure prints out.txt or the file lacking the pattern).
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 2
pass=0
fail=0
check() {
  local name=$1 want=$2 got=$3
  if [ "$want" != "$got" ]; then
    echo "FAIL: $name: exit code $got, expected $want"; [ -f out.txt ] && cat out.txt; fail=$((fail + 1)); return
  fi
  if [ $# -ge 5 ] && ! grep -q -- "$4" "$5"; then
    echo "FAIL: $name: output lacks '$4':"; cat "$5"; fail=$((fail + 1)); return
  fi
  pass=$((pass + 1))
}
