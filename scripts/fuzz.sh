#!/usr/bin/env bash
# Fuzzes the scene and camera readers with libFuzzer (clang, AddressSanitizer and
# UndefinedBehaviorSanitizer), each harness for the same number of seconds:
#   bash scripts/fuzz.sh [SECONDS [HARNESS...]]   (default 60 s each of obj mtl mgf camera;
#                                                  CI runs 20)
# Seeds are the scenes of data/ and, where present, of ../shared/scenes/mgf. An input that
# crashes, hangs or takes over 2 GiB stops the run; it is kept in build-fuzz/found/ and
# belongs, once fixed, in tests/fuzz_regressions/<harness>/, which the test suite reads back.
# Inputs are at most 64 KiB. A hang is 1 s of the Release build; the instrumented build runs
# 10-25x slower (the hospital's coatrack: 0.4 s against 10 s), so the fuzzers allow 10 s
# (FUZZ_TIMEOUT) and the regression inputs are timed by the test suite in Release.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
harnesses=("${@:2}")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(obj mtl mgf camera)
timeout=${FUZZ_TIMEOUT:-10}
bash scripts/setup.sh --fuzz
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DHRAD_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)"

mkdir -p build-fuzz/found
for harness in "${harnesses[@]}"; do
  # Seeds per harness, so that runs of different harnesses can go side by side.
  seeds=build-fuzz/seeds/$harness
  rm -rf "$seeds" && mkdir -p "$seeds"
  case $harness in
    obj) cp data/*.obj "$seeds/" ;;
    mtl) cp data/*.mtl "$seeds/" ;;
    camera) cp data/*.camera "$seeds/" ;;
    mgf)
      cp data/*.mgf "$seeds/"
      if [ -d ../shared/scenes/mgf ]; then find ../shared/scenes/mgf -name '*.mgf' -size -64k -exec cp -t "$seeds/" {} +; fi
      ;;
    *) echo "fuzz: no harness '$harness' (obj mtl mgf camera)" >&2; exit 1 ;;
  esac
  if [ -d "tests/fuzz_regressions/$harness" ]; then cp tests/fuzz_regressions/"$harness"/* "$seeds/"; fi
  corpus=build-fuzz/corpus/$harness
  mkdir -p "$corpus"
  echo "fuzz: $harness for $seconds s"
  log=build-fuzz/$harness.log
  status=0
  build-fuzz/bin/${harness}_fuzzer "$corpus" "$seeds" -max_total_time="$seconds" -max_len=65536 \
    -timeout="$timeout" -rss_limit_mb=2048 -malloc_limit_mb=2048 -artifact_prefix="build-fuzz/found/$harness-" \
    -print_final_stats=1 >"$log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|^SUMMARY|^artifact_prefix|Test unit written" "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -40 "$log" >&2
    echo "fuzz: $harness failed (exit $status); the input is in build-fuzz/found/, the log in $log" >&2
    exit 1
  fi
done
echo "fuzz: clean"
