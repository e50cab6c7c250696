#!/usr/bin/env bash
# Set up, build and run every test through ctest:
#   bash scripts/test.sh              the Release build in build/
#   bash scripts/test.sh --sanitize   the same suite built with AddressSanitizer and
#                                     UndefinedBehaviorSanitizer in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  bash scripts/setup.sh
  # -O1 with line tables: the instrumented build compiles in half the time of -O2 -g, and its
  # reports still name file and line.
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DHRAD_SANITIZE=ON
  cmake --build build-sanitize -j "$(nproc)"
  # Any report fails the test it happens in. Leaks are looked for in hrad's own code: the
  # suppressions name the system libraries (X, Mesa, fontconfig) that keep what they allocate
  # until the process ends.
  # intercept_tls_get_addr=0: GCC 12's LeakSanitizer guesses the size of a run-time loaded
  # library's thread-local block from a header glibc no longer writes, and now and then reads a
  # wrong one (seen: 0x3f61-0x1800005063 on the main thread of a process that had rendered). Its
  # check at exit then crashes ("Tracer caught signal 11"): one stop's CI failed so, and a
  # sanitized `hrad bench` here in 2 of about 17 runs. hrad's own thread_locals are in static
  # TLS, which LeakSanitizer still scans.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:intercept_tls_get_addr=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
  cd build-sanitize
  ctest --output-on-failure -j "$(nproc)"
  exit 0
fi
bash scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)"
