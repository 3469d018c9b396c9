#!/usr/bin/env bash
# The whole soft-board world on real vcan (inside user-mode Linux:
# tests/e2e/CMakeLists.txt): hycol-motorsim (drives + MuJoCo, the clock),
# hycol-softboard (the gateway), hycol-pilot (the controller, a scenario).
#
#   pilot_tracks.sh BIN_DIR MODEL URDF SCENARIO TICKS TOLERANCE OUT_DIR
#
# Asserts: the pilot's arm request arms the gateway within 0.15 s (its
# re-arm rule: every drive fresh for rearm_ticks), it stays ARMED without a
# fault, and every joint ends within TOLERANCE rad of the scenario's last
# waypoint. Logs: candump -L traffic, the pilot's and the simulator's CSVs.
set -euo pipefail
bin=$1 model=$2 urdf=$3 scenario=$4 ticks=$5 tolerance=$6 out=$7
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"
mkdir -p "$out"
rm -rf "${out:?}"/*
start_candump "$out"
run_world "$bin" "$model" "$urdf" "$scenario" "$ticks" on "$out"
stop_candump
cat "$out/pilot.txt" "$out/pilot.err" "$out/softboard.txt" "$out/motorsim.txt"

armed_us=$(sed -n 's/^t=\([0-9]*\) us: gateway ARMED.*/\1/p' "$out/pilot.err" | head -1)
[[ -n "$armed_us" && $armed_us -le 150000 ]] || fail "armed at ${armed_us:-never} us (0.15 s at most)"
# The scenario's last waypoint against where the simulator's joints ended.
last=$(grep -E '^\s*- \{t:' "$scenario" | tail -1 | sed 's/.*q: \[\(.*\)\]}.*/\1/' | tr -d ' ')
IFS=, read -r -a target <<< "$last"
grep '^motor ' "$out/motorsim.txt" > "$out/motors.txt"  # (no /dev/fd for <(...) inside user-mode Linux)
while read -r line; do
  j=$(sed -n 's/^motor \([0-9]*\) .*/\1/p' <<< "$line")
  q=$(sed -n 's/.* q \([-0-9.]*\) rad.*/\1/p' <<< "$line")
  awk -v q="$q" -v t="${target[$j]}" -v tol="$tolerance" 'BEGIN { d = q - t; if (d < 0) d = -d; exit !(d <= tol) }' ||
    fail "joint $j ended at $q rad, the scenario's ${target[$j]} rad, beyond $tolerance: $line"
done < "$out/motors.txt"
echo "PASS: armed at $armed_us us, ARMED without a fault for $ticks ticks, every joint within $tolerance rad of its target"
