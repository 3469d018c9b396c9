#!/usr/bin/env bash
# Cortex-M check in one command (docs/cortex-m.md):
#
#   boards/qemu-mps2/check.sh HOST_BUILD_DIR [GOLDEN_DIR]
#
# 1. runs HOST_BUILD_DIR's hycol-fw-golden (building that one target first
#    if it is missing) to write golden_<name>.c for every generated model
#    into GOLDEN_DIR (default HOST_BUILD_DIR/qemu-golden);
# 2. configures and builds the cortex-m4f (build/m4f) and cortex-m3
#    (build/m3) presets with -DHYCOL_GOLDEN_DIR=GOLDEN_DIR;
# 3. runs their ctest (the golden vectors under QEMU, the board self-tests,
#    the size reports) and prints the summary lines.
# Exits non-zero when any step fails. Environment: HYCOL_CORTEX_PRESETS
# (default "cortex-m4f cortex-m3"), HYCOL_GOLDEN_COUNT (default 64).
set -uo pipefail

usage() { echo "usage: $0 HOST_BUILD_DIR [GOLDEN_DIR]" >&2; exit 2; }
[[ $# -ge 1 && $# -le 2 ]] || usage
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
host_build=$(cd "$1" 2>/dev/null && pwd) || { echo "check.sh: no host build dir $1" >&2; exit 2; }
golden_dir=${2:-$host_build/qemu-golden}
presets=${HYCOL_CORTEX_PRESETS:-cortex-m4f cortex-m3}
count=${HYCOL_GOLDEN_COUNT:-64}

say() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

for tool in arm-none-eabi-gcc qemu-system-arm cmake ctest ninja; do
  command -v "$tool" >/dev/null || { echo "check.sh: $tool not found (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm cmake ninja-build)" >&2; exit 1; }
done

gen=$host_build/tests/qemu/hycol-fw-golden
# Always (a no-op when up to date): a stale generator would write vectors of old tables.
cmake --build "$host_build" --target hycol-fw-golden >/dev/null || { echo "check.sh: cannot build hycol-fw-golden in $host_build" >&2; exit 1; }
mkdir -p "$golden_dir"
say "golden vectors -> $golden_dir"
"$gen" --out "$golden_dir" --count "$count" || { echo "check.sh: hycol-fw-golden failed" >&2; exit 1; }
# The fixed-point loop's run on the host: the CRC the Cortex-M3 run must match.
cmake --build "$host_build" --target hycol-fw-gateway-golden >/dev/null ||
  { echo "check.sh: cannot build hycol-fw-gateway-golden in $host_build" >&2; exit 1; }
for exe in "$host_build"/tests/qemu/hycol-fw-gateway-golden-*; do
  name=${exe##*/hycol-fw-gateway-golden-}
  "$exe" "$golden_dir/golden_gateway_$name.h" || { echo "check.sh: $exe failed" >&2; exit 1; }
done

cd "$root"
status=0
summary=()
for preset in $presets; do
  say "configure + build ($preset)"
  if ! cmake --preset "$preset" -DHYCOL_GOLDEN_DIR="$golden_dir" >/dev/null; then
    echo "check.sh: configuring $preset failed" >&2; status=1; continue
  fi
  if ! cmake --build --preset "$preset"; then
    echo "check.sh: building $preset failed" >&2; status=1; continue
  fi
  say "ctest ($preset)"
  log=$(mktemp)
  ctest --preset "$preset" 2>&1 | tee "$log"
  [[ ${PIPESTATUS[0]} -eq 0 ]] || { echo "check.sh: ctest $preset failed" >&2; status=1; }
  while IFS= read -r line; do summary+=("$preset: $line"); done < <(grep -oE '(SUMMARY|SIZE) .*' "$log")
  # RAM of one evaluation: the static RAM of the size probe + the painted stack.
  while IFS= read -r model; do
    ram=$(grep -oE "SIZE $model [^:]*:.*static RAM [0-9]+" "$log" | grep -oE '[0-9]+$' | head -1)
    stack=$(grep -oE "SUMMARY $model .*stack=[0-9]+" "$log" | grep -oE 'stack=[0-9]+' | head -1 | cut -d= -f2)
    if [[ -n $ram && -n $stack ]]; then
      total=$((ram + stack))
      verdict="met"; [[ $total -le 8192 ]] || verdict="NOT met"
      summary+=("$preset: RAM $model: static $ram B + stack $stack B = $total B (goal <= 8192: $verdict)")
    fi
  done < <(grep -oE 'SIZE [A-Za-z0-9_]+' "$log" | awk '{print $2}' | sort -u)
  rm -f "$log"
done

say "summary"
printf '%s\n' "${summary[@]}"
if [[ $status -eq 0 ]]; then say "Cortex-M check: PASS"; else say "Cortex-M check: FAIL"; fi
exit $status
