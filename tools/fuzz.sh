#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan, UBSan) and runs each for a given time,
# then prints how many inputs each ran and what it found. Usage:
#   tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 60 s; targets: graph gltf
#                                                       shader_include spirv_cache shader_pass)
# The corpus grows in build/fuzz/corpus/<target>/ from run to run, seeded from assets/, shaders/ and
# tests/ (tools/fuzz/seeds.py). A crash is written to build/fuzz/crashes/<target>/; add it to
# tests/fuzz/regressions/<target>/ so the test suite replays it. Exits non-zero when any target found
# a crash, a leak or a time-out. Two targets run at a time (SHROUD_FUZZ_JOBS to change);
# SHROUD_FUZZ_RUNS=N stops each target after N inputs if that comes before the time.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
((${#targets[@]})) || targets=(graph gltf shader_include spirv_cache shader_pass)
jobs="${SHROUD_FUZZ_JOBS:-2}"
runs="${SHROUD_FUZZ_RUNS:--1}"

bash tools/setup.sh fuzz
spirv_cache_dir=()
[ -d build/release/spirv-cache ] && spirv_cache_dir=(build/release/spirv-cache)
python3 tools/fuzz/seeds.py . build/fuzz/seeds "${spirv_cache_dir[@]}" >/dev/null
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

run_one() {
  local t="$1" log="build/fuzz/logs/$1.log"
  mkdir -p "build/fuzz/corpus/$t" "build/fuzz/crashes/$t" build/fuzz/logs
  set +e
  "build/fuzz/tests/fuzz/shroud_fuzz_$t" -max_total_time="$seconds" -runs="$runs" -print_final_stats=1 -timeout=20 \
    -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="build/fuzz/crashes/$t/" \
    "build/fuzz/corpus/$t" "build/fuzz/seeds/$t" >"$log" 2>&1
  echo $? >"build/fuzz/logs/$t.rc"
  set -e
}

for t in "${targets[@]}"; do
  [ -x "build/fuzz/tests/fuzz/shroud_fuzz_$t" ] || { echo "fuzz: no target '$t'" >&2; exit 2; }
done
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n; running=$((running - 1)); fi
done
wait

status=0
printf '%-16s %12s %10s %8s  %s\n' target executions "exec/s" corpus result
for t in "${targets[@]}"; do
  log="build/fuzz/logs/$t.log"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  corpus=$(find "build/fuzz/corpus/$t" -type f | wc -l)
  rc=$(cat "build/fuzz/logs/$t.rc")
  result="ok"
  if [ "$rc" != 0 ]; then
    result="FOUND (exit $rc): see $log and build/fuzz/crashes/$t/"
    status=1
  fi
  printf '%-16s %12s %10s %8s  %s\n' "$t" "${execs:-0}" "${speed:-0}" "$corpus" "$result"
done
exit $status
