#!/usr/bin/env bash
# CI job: the whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (GCC), any
# report is fatal.  The work-precision bench is left out (it measures speed, and is 10x slower here).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -B build-asan -DCMAKE_BUILD_TYPE=Debug -DMGD_WERROR=ON \
  -DCMAKE_CXX_FLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -LE bench -j2
