#!/usr/bin/env bash
# Checks that every C++ source is formatted as .clang-format says (clang-format 14, Debian's);
# installs it when missing and run as root. With --fix, formats them instead.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format-14 >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: clang-format-14 is missing; run as root or install it" >&2
    exit 2
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends clang-format-14 >/dev/null
fi
# tb/layers holds sources that exist to be compiled, or to fail to, as they are.
# Files not yet added count too: a new file is checked before its first commit.
mapfile -t files < <(git ls-files --cached --others --exclude-standard 'sc_models/*.h' 'sc_models/*.cpp' 'tb/*.h' 'tb/*.cpp' |
                     grep -v '^tb/layers/')
if [ "${1:-}" = "--fix" ]; then
  clang-format-14 -i "${files[@]}"
else
  clang-format-14 --dry-run --Werror "${files[@]}"
  echo "format: ${#files[@]} files as .clang-format says"
fi
