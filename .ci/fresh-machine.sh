#!/usr/bin/env bash
# CI step: a fresh Debian 12 machine, as far as one can be made on this one. Removes every package the
# project installs (tools/setup.sh --list-packages) except the toolchain it cannot remove under itself
# (compiler, cmake, pkg-config, git, python3), then runs the README's first command, which must install
# them again, build and render the sample scene. A package the README's command forgets fails here.
#
# Only the listed packages go: when the removal would take anything else with it (another package that
# depends on one of them), nothing is removed and the step is skipped with a warning. Whatever happens, the removed
# packages are installed again on exit, so the steps after this one find the machine as it was.
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if sudo -n true 2>/dev/null; then sudo="sudo"; else
    echo "ci: warning: not root and no sudo: the fresh-machine step cannot remove packages; skipped" >&2
    exit 0
  fi
fi
listed=$(bash tools/setup.sh --list-packages)
[ -n "$listed" ] || { echo "ci: tools/setup.sh --list-packages listed nothing" >&2; exit 1; }
keep=" build-essential cmake pkg-config git python3 "
remove=()
for p in $listed; do
  [[ "$keep" == *" $p "* ]] && continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && remove+=("$p")
done

reinstall() {
  if ((${#remove[@]})); then
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${remove[@]}" \
      >/dev/null || echo "ci: warning: could not reinstall ${remove[*]}" >&2
  fi
}

if ((${#remove[@]})); then
  # What apt would remove, listed packages or not.
  would=$($sudo apt-get -s remove "${remove[@]}" | awk '/^Remv /{print $2}')
  extra=()
  for p in $would; do
    [[ " ${remove[*]} " == *" $p "* ]] || extra+=("$p")
  done
  if ((${#extra[@]})); then
    # Not this step's to break: the machine has other software built on the project's packages.
    echo "ci: warning: removing the project's packages would also remove ${extra[*]}; the fresh-machine" \
      "step is skipped on this machine" >&2
    exit 0
  fi
  trap reinstall EXIT
  echo "ci: removing ${remove[*]}"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq "${remove[@]}" >/dev/null
fi

# The README's first command, in a tree with no build folder.
rm -rf build/release
first=$(grep -m1 -o '^bash tools/[a-z]*\.sh' README.md || true)
[ "$first" = "bash tools/run.sh" ] || { echo "ci: the README's first command is '$first', not tools/run.sh" >&2; exit 1; }
env -u DISPLAY -u WAYLAND_DISPLAY bash tools/run.sh --out build/fresh-machine
[ -s build/fresh-machine/frame_0000.png ] || { echo "ci: the first run wrote no frame" >&2; exit 1; }
echo "ci: fresh-machine step ok"
