#!/usr/bin/env bash
# Installs what raycross needs from Debian's packages (when run as root and something is
# missing) and builds it. See usage() or `tools/setup.sh --help`.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
usage: tools/setup.sh [--fuzz] [-DNAME=VALUE ...]

Installs the Debian packages raycross needs when they are missing (as root) and builds it.

  (no option)   build raycross and its tests into build/ (or $RAYCROSS_BUILD_DIR)
  --fuzz        also install clang and libFuzzer, and build only the loaders' fuzz target with
                clang, ASan and UBSan into build-fuzz/ (or $RAYCROSS_BUILD_DIR);
                run it with tb/fuzz/run.sh (docs/fuzzing.md)
  -DNAME=VALUE  passed to CMake's configure step, e.g. -DRAYCROSS_SANITIZE=ON
  -h, --help    print this and exit
EOF
}

fuzz=0
cmake_args=()
for arg in "$@"; do
  case "$arg" in
    -h | --help) usage; exit 0 ;;
    --fuzz) fuzz=1 ;;
    -D*) cmake_args+=("$arg") ;;
    *)
      echo "error: unknown argument '$arg' (see tools/setup.sh --help)" >&2
      exit 2
      ;;
  esac
done

# Assimp reads mesh models, Qhull finds their hulls, libpng writes the pictures; Embree 3 is the
# tests' independent ray-tracing oracle, and assimp-testmodels the real models they import;
# python3-venv makes tools/setup-python.sh's .venv (the plots, the explore search).
packages=(build-essential cmake ninja-build pkg-config libsystemc-dev libglm-dev python3-venv
          libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libboost-dev
          libassimp-dev libqhull-dev libpng-dev libembree-dev assimp-testmodels)
# clang 14 is Debian 12's; libclang-rt-14-dev holds -fsanitize=fuzzer's runtime, llvm the
# symbolizer that puts file and line into sanitizer reports.
if [ "$fuzz" -eq 1 ]; then
  packages+=(clang libclang-rt-14-dev libfuzzer-14-dev llvm)
fi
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

if [ "$fuzz" -eq 1 ]; then
  build="${RAYCROSS_BUILD_DIR:-build-fuzz}"
  # -O2 with debug lines for the reports, and without NDEBUG: an assert is a finding too.
  cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g" \
    -DRAYCROSS_FUZZ=ON -DRAYCROSS_TESTS=OFF ${cmake_args[@]+"${cmake_args[@]}"} >/dev/null
  cmake --build "$build" -j "$(nproc)" --target raycross_fuzz
  exit 0
fi

build="${RAYCROSS_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  ${cmake_args[@]+"${cmake_args[@]}"} >/dev/null
cmake --build "$build" -j "$(nproc)"
