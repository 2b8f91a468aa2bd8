#!/bin/sh
# Validates every model in assets/models with the Khronos glTF validator (npm package gltf-validator,
# installed on first use into build/gltf-validator). Exits non-zero when any file has an error.
#   tools/assetgen/validate.sh [models folder]
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
models=${1:-"$root/assets/models"}
validator="$root/build/gltf-validator"
if [ ! -f "$validator/node_modules/gltf-validator/package.json" ]; then
    mkdir -p "$validator"
    (cd "$validator" && { [ -f package.json ] || npm init -y >/dev/null; } && npm install --no-audit --no-fund gltf-validator >/dev/null)
fi
set --
for f in "$models"/*.gltf "$models"/*.glb; do
    [ -e "$f" ] && set -- "$@" "$f"
done
if [ $# -eq 0 ]; then
    echo "validate.sh: no .gltf or .glb files in $models" >&2
    exit 1
fi
exec node "$root/tools/assetgen/validate.mjs" "$validator/node_modules/gltf-validator" "$@"
