#!/usr/bin/env bash
# Installs the Debian 12 packages Shroud needs (only those missing), then configures and builds a
# CMake preset. Usage: tools/setup.sh [release|debug|asan|fuzz|--list-packages]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"

packages=(
  build-essential cmake pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-dev glslang-tools libglfw3-dev libglm-dev libtinygltf-dev libmeshoptimizer-dev libtomlplusplus-dev libstb-dev
  libimgui-dev libembree-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth xdotool graphviz python3-matplotlib
)
# The fuzz preset builds with clang and links libFuzzer (tools/fuzz.sh).
[ "$preset" != fuzz ] || packages+=(clang libclang-rt-14-dev python3)
# --list-packages: print them (.ci/fresh-machine.sh removes them to start from scratch).
if [ "$preset" = --list-packages ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
