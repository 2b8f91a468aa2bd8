#!/bin/sh
# Runs a command with an X display: the caller's when DISPLAY is set, otherwise a private Xvfb through
# xvfb-run (Debian package xvfb, which tools/setup.sh installs). Without either it fails, so a window
# test never turns into a skip.
#   tests/support/with-display.sh COMMAND [ARGS...]
set -eu
if [ -n "${DISPLAY:-}" ]; then
    exec "$@"
fi
if ! command -v xvfb-run >/dev/null 2>&1; then
    echo "with-display.sh: no DISPLAY and no xvfb-run (apt-get install xvfb)" >&2
    exit 1
fi
exec xvfb-run -a -s "-screen 0 640x480x24" "$@"
