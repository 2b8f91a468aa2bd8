#!/usr/bin/env bash
# Reads a ctest log and fails when a test was skipped (or did not run) that tests/allowed-skips.txt
# does not list for this preset; prints every skip with its reason either way.
#   tools/check-skips.sh PRESET CTEST_LOG
set -euo pipefail
preset="$1"
log="$2"
allowed="$(dirname "$0")/../tests/allowed-skips.txt"
# ctest's summary lists them as "<tab> 95 - vk.Window.SwapchainPresentsClearedFrames (Skipped)".
mapfile -t skipped < <(sed -n 's/^[[:space:]]*[0-9][0-9]* - \(.*\) (\(Skipped\|Disabled\|Not Run\))$/\1/p' "$log")
bad=0
for name in "${skipped[@]}"; do
    # "preset | name | reason": names may hold spaces (parameterised tests), so split on " | ".
    reason=$(awk -F' [|] ' -v p="$preset" -v n="$name" '!/^#/ && NF >= 3 && ($1 == p || $1 == "*") && $2 == n {
                 print $3; exit }' "$allowed")
    if [ -n "$reason" ]; then
        echo "skipped, allowed: $name: $reason"
    else
        echo "skipped, NOT allowed: $name (a skip fails the run; fix it or list it in tests/allowed-skips.txt with its reason)" >&2
        bad=1
    fi
done
if [ "${#skipped[@]}" -eq 0 ]; then
    echo "0 tests skipped"
fi
exit "$bad"
