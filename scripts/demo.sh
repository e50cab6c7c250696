#!/usr/bin/env bash
# The main job, the paper's experiment: set up, build, then solve the embedded office with the
# six oracles by hierarchical Monte Carlo radiosity at the paper's 268,500 radiosity rays and
# about 19,000 leaves each, and compare them in its two views (Fig. 1: the room; Fig. 2: the
# chair and its shadow), shaded and meshed, each with its error against a path-traced
# reference of the office (figures, table and bundle in out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/hrad reference office --points 3000 --paths 4096 --seed 2 -o out/reference.vtp
./build/bin/hrad compare office --method hmcr --rays 268500 \
  --oracles tp,ks,rs,ti,is,mi --target-elements 19000 --reference out/reference.vtp -o out
