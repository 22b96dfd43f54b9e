#!/usr/bin/env bash
# Installs what lever needs from Debian 12 (when missing) and builds it in ./build (Release).
# Run as root on a fresh machine, or as a user who already has the packages.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libsundials-dev libsuitesparse-dev
          libtomlplusplus-dev libcli11-dev libmatio-dev libgtest-dev libbenchmark-dev
          chromium clang libclang-rt-14-dev)  # chromium: the charts' browser tests and `lever plot --png`;
                                               # clang: the sanitizer and fuzz build (scripts/sanitize.sh)
command -v npm >/dev/null || packages+=(npm)  # browser libraries (web/package.json); a nodejs with npm will do
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# uPlot, embedded in lever's HTML, and playwright-core, which drives chromium in the tests (no browser download).
npm ci --prefix web --no-audit --no-fund --loglevel=error

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
