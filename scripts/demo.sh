#!/usr/bin/env bash
# The main job on the embedded Cornell box: set up, build, then solve it with the six oracles
# at 5,000 leaves each and compare them (figures, table and bundle in out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/hrad compare data/cornell_box.obj --oracles tp,ks,rs,ti,is,mi --target-elements 5000 -o out
