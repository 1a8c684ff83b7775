#!/usr/bin/env bash
# CI fuzz job (issue "Robustness", item 4): build the libFuzzer targets of fuzz/ with clang's
# -fsanitize=fuzzer,address,undefined and run each one for FUZZ_SECONDS (default 60) on a copy of
# its seed corpus.  Prints executions per second and total executions per target; exits non-zero
# if any target crashes, leaks, reports undefined behaviour, runs out of memory or times out.
# Crash inputs are kept in build-fuzz/artifacts/ (reproduce: ./build-fuzz/TARGET ARTIFACT).
# Works from a clean clone on a fresh Debian 12 machine as root: installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive

FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_SEED=${FUZZ_SEED:-}  # libFuzzer's -seed (default: random, printed in the summary)
targets=(fuzz_material fuzz_path fuzz_csv)
build=build-fuzz

# ---------------------------------------------------------------- tools
fuzzer_links() {  # clang++ can build and link a libFuzzer target with the sanitizers
  local probe
  probe=$(mktemp -d)
  printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' >"$probe/p.cpp"
  clang++ -fsanitize=fuzzer,address,undefined "$probe/p.cpp" -o "$probe/p" >/dev/null 2>&1
  local rc=$?
  rm -rf "$probe"
  return $rc
}
packages=(cmake make clang libclang-rt-14-dev libeigen3-dev)  # Debian 12 names (clang 14)
missing=()
if command -v dpkg-query >/dev/null; then
  for p in "${packages[@]}"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" = "install ok installed" ] || missing+=("$p")
  done
fi
if [ ${#missing[@]} -gt 0 ] || ! command -v clang++ >/dev/null || ! fuzzer_links; then
  if command -v apt-get >/dev/null && [ "$(id -u)" -eq 0 ]; then
    echo "== fuzz: installing ${missing[*]:-clang libclang-rt-14-dev}"
    apt-get update
    apt-get install -y "${packages[@]}"
  fi
fi
fuzzer_links || { echo "fuzz: clang++ cannot link -fsanitize=fuzzer (install clang and libclang-rt-14-dev)" >&2; exit 1; }

# ---------------------------------------------------------------- build
echo "== fuzz: build ($(clang++ --version | head -n 1))"
cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER=clang++
cmake --build "$build" -j"$(nproc)"

# ---------------------------------------------------------------- run
work="$build/run"
rm -rf "$work" "$build/artifacts"
mkdir -p "$work/tmp" "$build/artifacts"
export TMPDIR="$PWD/$work/tmp"  # fuzz_path makes its private table directory here
summary=()
failed=0
for t in "${targets[@]}"; do
  corpus="$work/corpus-$t"
  cp -r "fuzz/corpus/$t" "$corpus"
  dict=fuzz/scene.dict
  [ "$t" = fuzz_csv ] && dict=fuzz/csv.dict
  log="$work/$t.log"
  echo "== fuzz: $t for ${FUZZ_SECONDS} s (seeds: $(ls "$corpus" | wc -l), log: $log)"
  seed_opt=()
  [ -n "$FUZZ_SEED" ] && seed_opt=(-seed="$FUZZ_SEED")
  rc=0
  "./$build/$t" "$corpus" "${seed_opt[@]}" -dict="$dict" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" >"$log" 2>&1 || rc=$?
  execs=$(awk '/stat::number_of_executed_units/ { print $2 }' "$log")
  rate=$(awk '/stat::average_exec_per_sec/ { print $2 }' "$log")
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -n 1 || true)
  seed=$(awk '/INFO: Seed:/ { print $3; exit }' "$log")
  if [ "$rc" -eq 0 ]; then
    result=ok
  else
    result="FAILED (exit $rc)"
    failed=1
    echo "---- $t: last lines of $log"
    grep -v -E '^#[0-9]+\s+(NEW|REDUCE|pulse)' "$log" | tail -n 60
    echo "---- crash inputs: $(ls "$build/artifacts/$t-"* 2>/dev/null | tr '\n' ' ')"
  fi
  summary+=("$(printf '%-14s %10s exec/s %12s executions  %-10s seed %-10s %s' "$t" "${rate:-?}" "${execs:-?}" \
    "${cov:-}" "${seed:-?}" "$result")")
done

echo "== fuzz: summary (${FUZZ_SECONDS} s per target)"
printf '%s\n' "${summary[@]}"
exit "$failed"
