#!/usr/bin/env bash
# Sets everything up and runs the sample scene: a window when a display exists, otherwise a headless
# render to PNG files (the program prints where it wrote them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh release
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec ./build/release/game/shroud-rts "$@"
else
  exec ./build/release/game/shroud-rts --headless --frames 3 --out out/headless "$@"
fi
