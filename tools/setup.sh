#!/usr/bin/env bash
# Installs what raycross needs from Debian's packages (when run as root and something is
# missing) and builds it into build/ (or $RAYCROSS_BUILD_DIR). Extra arguments go to CMake's
# configure step, e.g. tools/setup.sh -DRAYCROSS_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config libsystemc-dev libglm-dev
          libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libboost-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: missing packages (${missing[*]}); run as root or install them" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build="${RAYCROSS_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
