#!/usr/bin/env bash
# The main job on the embedded Cornell box: set up, build, describe the scene and write its
# patches to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/bin/hrad info data/cornell_box.obj -o out/cornell_box_patches.vtu
