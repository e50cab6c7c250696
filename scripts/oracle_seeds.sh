#!/usr/bin/env bash
# The README's table of oracles over seeds: linear RMS of each oracle on the Cornell box, for
# seeds 1 to N (3 unless --seeds), at each leaf budget, and the mean, against one reference.
# Extra arguments go to every solve (for example --clustering).
#   scripts/oracle_seeds.sh [-o DIR] [--leaves 5000,20000] [--oracles tp,ks,rs,ti,is,mi] [--seeds N] [solve options]
set -euo pipefail
cd "$(dirname "$0")/.."
hrad=./build/bin/hrad
out=out/seeds leaves=5000,20000 oracles=tp,ti,rs,is,ks,mi seeds=3 extra=()
while (($#)); do
  case $1 in
    -o) out=$2; shift 2 ;;
    --leaves) leaves=$2; shift 2 ;;
    --oracles) oracles=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    *) extra+=("$1"); shift ;;
  esac
done
mkdir -p "$out"
ref=$out/reference.vtp
[[ -f $ref ]] || "$hrad" reference data/cornell_box.obj --points 4000 --paths 1024 --seed 2 --threads 2 -o "$ref" >/dev/null
printf '| oracle | leaves |'; for ((seed = 1; seed <= seeds; ++seed)); do printf ' seed %d |' "$seed"; done
printf ' mean |\n|---|---|'; for ((seed = 1; seed <= seeds; ++seed)); do printf -- '---|'; done; printf -- '---|\n'
for n in ${leaves//,/ }; do
  for oracle in ${oracles//,/ }; do
    rms=()
    for ((seed = 1; seed <= seeds; ++seed)); do
      dir=$out/$oracle-$n-$seed
      "$hrad" solve data/cornell_box.obj --oracle "$oracle" --target-elements "$n" --threads 2 --seed "$seed" \
        "${extra[@]}" -o "$dir" >"$dir.log"
      rms+=("$("$hrad" error "$dir/leaves.vtu" "$ref" | awk '$1 == "linear" && $2 == "rms" {printf "%.2f", 100 * $3; exit}')")
    done
    mean=$(printf '%s\n' "${rms[@]}" | awk '{s += $1} END {printf "%.2f", s / NR}')
    printf '| %s | %s |' "$oracle" "$n"; printf ' %s |' "${rms[@]}"; printf ' %s%% |\n' "$mean"
  done
done
