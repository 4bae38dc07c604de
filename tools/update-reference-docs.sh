#!/usr/bin/env bash
# Rewrites the generated tables of docs/configuration.md and docs/format.md from `raycross keys`
# (the schema in sc_models/input/config_schema.cpp, the catalogue in
# sc_models/architecture/stats_catalogue.cpp). tb/cli/test_reference_docs.cpp checks they agree.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/raycross}"
python3 - "$bin" <<'PY'
import subprocess, sys
bin = sys.argv[1]
def replace(path, begin, end, text):
    doc = open(path).read()
    a = doc.index(begin) + len(begin)
    b = doc.index(end)
    open(path, "w").write(doc[:a] + "\n" + text + doc[b:])
replace("docs/configuration.md", "<!-- begin: raycross keys -->", "<!-- end: raycross keys -->",
        subprocess.run([bin, "keys"], check=True, capture_output=True, text=True).stdout)
replace("docs/format.md", "<!-- begin: raycross keys --stats -->",
        "<!-- end: raycross keys --stats -->",
        subprocess.run([bin, "keys", "--stats"], check=True, capture_output=True,
                       text=True).stdout)
PY
