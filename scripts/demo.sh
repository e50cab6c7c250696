#!/usr/bin/env bash
# The main job on the embedded Cornell box: set up, build, describe the scene, and solve it
# with the mutual-information oracle at 5,000 leaves, writing everything ParaView opens to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/bin/hrad info data/cornell_box.obj -o out/cornell_box_patches.vtu
./build/bin/hrad solve data/cornell_box.obj --oracle mi --target-elements 5000 --links --write-passes -o out/mi
