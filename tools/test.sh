#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: graph tests (no GPU), Vulkan, shader and GPU
# tests on lavapipe with the Khronos validation layer and synchronization validation on, the window
# tests under Xvfb when there is no display; any skip not in tests/allowed-skips.txt fails the run.
# Usage: tools/test.sh [release|asan]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
bash tools/setup.sh "$preset"
# Tests never use the user's shader cache.
export SHROUD_SHADER_CACHE="$PWD/build/$preset/spirv-cache"
# Window tests get a display of their own (Xvfb) when there is none; a skip fails the run unless
# tests/allowed-skips.txt lists it with its reason (tools/check-skips.sh prints them all).
log="build/$preset/ctest.log"
status=0
ctest --preset "$preset" -j 2 --timeout 900 2>&1 | tee "$log" || status=$?
bash tools/check-skips.sh "$preset" "$log" || status=1
exit "$status"
