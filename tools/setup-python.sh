#!/usr/bin/env bash
# Creates .venv with the packages of tools/requirements.txt (from PyPI): the plot scripts'
# matplotlib, the explore search's Optuna and PyYAML, and pytest for their tests. Idempotent,
# and safe to run twice at once (the tests run it in parallel): it installs again only when
# requirements.txt has changed since the last install.
set -euo pipefail
cd "$(dirname "$0")/.."
exec 9>.venv.lock
flock 9
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
if ! cmp -s tools/requirements.txt .venv/requirements.installed; then
  .venv/bin/pip install -q --disable-pip-version-check -r tools/requirements.txt
  cp tools/requirements.txt .venv/requirements.installed
fi
