#!/usr/bin/env bash
# Run by AppTest under xvfb-run: shroud-rts in a large window (a few frames a second on lavapipe),
# driven with xdotool: 21 taps of F1 and 20 clicks on the ground, each 30 ms long, then a 30 ms click
# on a unit followed at once by a move of the mouse far away. The odd number of taps leaves the overlay
# panel hidden, so the unit (which may stand where the panel was, at the left) is not under it: a press
# the panel takes never reaches the game. Usage: input_session.sh RTS OUT_DIR LOG
set -u
rts=$1 out=$2 log=$3
"$rts" --width 1920 --height 1080 --log-input --out "$out" >"$log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  grep -q "input: ready" "$log" && break
  kill -0 "$pid" 2>/dev/null || exit 1
  sleep 0.5
done
wid=$(xdotool search --sync --name '^Shroud$' | head -1)
xdotool windowfocus --sync "$wid" 2>/dev/null || true
sleep 1
for _ in $(seq 1 21); do
  xdotool keydown F1; sleep 0.03; xdotool keyup F1; sleep 0.25
done
xdotool mousemove --window "$wid" 1500 850
for _ in $(seq 1 20); do
  xdotool mousedown 1; sleep 0.03; xdotool mouseup 1; sleep 0.25
done
if read -r x y < <(sed -n 's/.*input: ready; unit [0-9]* at \([0-9]*\),\([0-9]*\)$/\1 \2/p' "$log"); then
  xdotool mousemove --window "$wid" "$x" "$y"; sleep 0.5
  xdotool mousedown 1; sleep 0.03; xdotool mouseup 1 mousemove --window "$wid" 200 1000
fi
sleep 2
xdotool key Escape
wait "$pid"
