#!/usr/bin/env bash
# Creates .venv with the packages the plot scripts use (from PyPI). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -c "import matplotlib" 2>/dev/null || .venv/bin/pip install -q -r tools/requirements.txt
