#!/usr/bin/env bash
# Installs the Debian 12 packages hrad needs to build, test and render headless; with --fuzz,
# also clang and its runtime libraries (libFuzzer, the sanitizers) for scripts/fuzz.sh.
# Skips packages that are already installed; run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
  libembree-dev libtbb-dev
  libopenmesh-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libvtk9-dev mpi-default-dev
  zlib1g-dev libssl-dev
  libx11-dev xvfb xauth
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run this script as root to install them" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
