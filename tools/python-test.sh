#!/usr/bin/env bash
# Runs Python test files with pytest in .venv, setting .venv up first (tools/setup-python.sh)
# when it is missing or out of date: ctest runs the tools' tests through this.
#   tools/python-test.sh tb/cli/test_plot_sweep.py [pytest options]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if ! "$root/tools/setup-python.sh"; then
  echo "error: tools/setup-python.sh could not set up .venv (PyPI unreachable?)" >&2
  exit 2
fi
cd "$root"
exec .venv/bin/python -m pytest -q -p no:cacheprovider "$@"
