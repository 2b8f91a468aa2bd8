#!/usr/bin/env bash
# CI step: a fresh Debian 12 machine, as far as one can be made on this one. Removes every package the
# project installs (tools/setup.sh --list-packages) except the toolchain it cannot remove under itself
# (compiler, cmake, pkg-config, git), then runs the README's first command, which must install them
# again, build and render the sample scene. A package the README's command forgets fails here.
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if sudo -n true 2>/dev/null; then sudo="sudo"; else
    echo "ci: warning: not root and no sudo; the fresh-machine step is skipped" >&2
    exit 0
  fi
fi
keep=" build-essential cmake pkg-config git python3 "
remove=()
for p in $(bash tools/setup.sh --list-packages); do
  [[ "$keep" == *" $p "* ]] && continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && remove+=("$p")
done
if ((${#remove[@]})); then
  echo "ci: removing ${remove[*]}"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get remove -y -qq "${remove[@]}" >/dev/null
fi
# The README's first command, in a tree with no build folder.
rm -rf build/release
first=$(grep -m1 -o '^bash tools/[a-z]*\.sh' README.md)
[ "$first" = "bash tools/run.sh" ] || { echo "ci: the README's first command is '$first', not tools/run.sh" >&2; exit 1; }
env -u DISPLAY -u WAYLAND_DISPLAY bash tools/run.sh --out build/fresh-machine
ls build/fresh-machine/frame_0000.png >/dev/null
echo "ci: fresh-machine step ok"
