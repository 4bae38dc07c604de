#!/usr/bin/env bash
# Writes the seed corpus of the loaders' fuzz target into DIR (default build-fuzz/seeds): every
# shipped config, sweep and scene (with the object table it names) in the fuzz input format
# (docs/fuzzing.md), the hand-written seeds of tb/fuzz/seeds/ and the reproducers of
# tb/fuzz/regressions/. DIR is emptied first, so it always matches the repository.
set -euo pipefail
cd "$(dirname "$0")/../.."

out="${1:-build-fuzz/seeds}"
rm -rf "$out"
mkdir -p "$out"

# One seed: the loader's name, then the file.
emit() {  # emit NAME LOADER FILE
  { printf '%s\n' "$2"; cat "$3"; } >"$out/$1"
}

for f in configs/*.yaml; do
  emit "config-$(basename "$f" .yaml)" config "$f"
done
for f in configs/sweeps/*.yaml; do
  emit "sweep-$(basename "$f" .yaml)" sweep "$f"
done
while IFS= read -r f; do
  name="scene-$(echo "${f#scenes/}" | tr / - | sed 's/\.yaml$//')"
  # The fuzz target writes a #@table section as objects.csv beside the scene: a scene with an
  # object table is renamed to that file and carries the table.
  table=$(sed -n 's/^objects:[[:space:]]*{[[:space:]]*file:[[:space:]]*\([^ }]*\).*/\1/p' "$f" |
          head -n 1)
  if [ -n "$table" ] && [ -f "$(dirname "$f")/$table" ]; then
    { printf 'scene\n'; sed "s|file:[[:space:]]*$table|file: objects.csv|" "$f"
      printf '#@table\n'; cat "$(dirname "$f")/$table"; } >"$out/$name"
  else
    emit "$name" scene "$f"
  fi
done < <(find scenes -name '*.yaml' | sort)

cp tb/fuzz/seeds/* tb/fuzz/regressions/* "$out/"
echo "$(ls "$out" | wc -l) seeds in $out"
