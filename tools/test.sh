#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: graph tests (no GPU), Vulkan, shader and GPU
# tests on lavapipe with the Khronos validation layer and synchronization validation on.
# Usage: tools/test.sh [release|asan]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
bash tools/setup.sh "$preset"
# Tests never use the user's shader cache.
export SHROUD_SHADER_CACHE="$PWD/build/$preset/spirv-cache"
ctest --preset "$preset" -j 2 --timeout 900
