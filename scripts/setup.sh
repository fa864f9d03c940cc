#!/usr/bin/env bash
# Installs whatever is missing (Debian and npm packages) and builds everything: the native core,
# command line and unit tests (build/native), the WebAssembly module (web/generated) and the
# built-in characters (public/characters). Safe to run again: it only does what is needed.
#
#   scripts/setup.sh            for running the app
#   scripts/setup.sh --tests    also what the tests need (Chromium for Playwright)
set -euo pipefail
cd "$(dirname "$0")/.."

want_tests=0
[ "${1:-}" = "--tests" ] && want_tests=1

packages=(cmake g++ make emscripten libeigen3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libgtest-dev)
[ "$want_tests" = 1 ] && packages+=(chromium)
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" != 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

node_major=$(node -p 'process.versions.node.split(".").map(Number).reduce((a, b, i) => i < 2 ? a * 100 + b : a)')
if [ "$node_major" -lt 2019 ]; then
  echo "setup: Node.js $(node --version) is too old: Vite needs 20.19 or newer" >&2
  exit 1
fi

if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "setup: installing npm packages"
  npm ci --no-audit --no-fund --loglevel=error
fi

jobs=$(nproc 2>/dev/null || echo 2)
echo "setup: building the native core (build/native)"
cmake -S . -B build/native -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/native -j"$jobs"

echo "setup: building the WebAssembly core (web/generated)"
if [ ! -f build/wasm/CMakeCache.txt ]; then
  emcmake cmake -S . -B build/wasm -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_CROSSCOMPILING_EMULATOR=/usr/bin/node;--no-experimental-fetch" >/dev/null
fi
cmake --build build/wasm -j"$jobs"

echo "setup: generating the built-in characters (public/characters)"
build/native/spheremorph generate public/characters >/dev/null
