#!/usr/bin/env bash
# A scenario that collides without the safety layer, run twice in the
# soft-board world on real vcan (inside user-mode Linux): --safety off, then
# on. The truth is FCL on the robot's meshes along the simulated trajectory
# (hycol validate --trajectory on hycol-motorsim's CSV, one row per ms).
#
#   scenario_collision.sh BIN_DIR HYCOL ROBOT_YAML MODEL URDF SCENARIO TICKS OUT_DIR
#
# Asserts: safety off, the meshes collide; safety on, no mesh collision over
# the whole run; both ARMED without a fault; every bus within the plan's
# load budget and every motor at >= 90 % of its planned rate (the wire of
# hycol-motorsim); the plots written.
# OUT_DIR/summary.txt has each run's closest pairs (mesh and model
# distances), the tracking error where the reference is free and the buses'
# loads, safety-*/truth.txt more; OUT_DIR/distances.svg,
# safety_torques.svg and feet.svg the plots (plot_scenario.sh: the model's
# closest pairs and the safety torques from safety-*/softboard.csv, the foot
# paths by `hycol fk --trajectory`).
set -euo pipefail
bin=$1 hycol=$2 robot=$3 model=$4 urdf=$5 scenario=$6 ticks=$7 out=$8
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"
mkdir -p "$out"
rm -rf "${out:?}"/*
: > "$out/summary.txt"
"$hycol" busplan "$robot" --json > "$out/plan.json" || fail "hycol busplan $robot failed"
export PLAN=$out/plan.json
for safety in off on; do
  mkdir -p "$out/safety-$safety"
  start_candump "$out/safety-$safety"
  run_world "$bin" "$model" "$urdf" "$scenario" "$ticks" "$safety" "$out/safety-$safety"
  stop_candump
  set +e
  "$hycol" validate "$robot" --trajectory "$out/safety-$safety/joints.csv" --tracking "$out/safety-$safety/pilot.csv" \
    > "$out/safety-$safety/truth.txt" 2>&1
  rc=$?
  set -e
  # The gateway's own view (telemetry at its rate): the closest capsule pair it saw.
  closest=$(awk -F, 'NR > 1 && $7 != "" { if (min == "" || $7 + 0 < min) { min = $7 + 0; pair = $8 } } END { print min " m (" pair ")" }' \
    "$out/safety-$safety/telemetry.csv")
  { echo "== safety $safety (exit $rc); the gateway's telemetry: closest capsule pair $closest"
    head -14 "$out/safety-$safety/truth.txt"
    grep '^tracking ' "$out/safety-$safety/truth.txt" || true
    grep '^bus .* load ' "$out/safety-$safety/motorsim.txt" || true
    grep '^instructions per tick' "$out/safety-$safety/softboard.txt" || true; } >> "$out/summary.txt"
  check_bus_plan "$out/safety-$safety/motorsim.txt"
  free=$(sed -n 's/^tracking where the reference is free .*: \([0-9]*\) of [0-9]* rows.*/\1/p' "$out/safety-$safety/truth.txt")
  [[ -n "$free" && $free -gt 0 ]] || fail "safety $safety: no row where the reference is free to measure the tracking on"
  [[ $(wc -l < "$out/safety-$safety/telemetry.csv") -gt 100 ]] || fail "safety $safety: fewer than 100 telemetry frames"
  case "$safety:$rc" in
    off:3) ;;
    off:*) fail "safety off: the meshes did not collide (exit $rc): the scenario does not test the layer" ;;
    on:0) ;;
    on:*) fail "safety on: the meshes collide (exit $rc): $(head -2 "$out/safety-$safety/truth.txt")" ;;
  esac
done
"$(dirname "${BASH_SOURCE[0]}")/plot_scenario.sh" "$hycol" "$robot" "$scenario" "$out" >> "$out/summary.txt"
cat "$out/summary.txt"
echo "PASS: a collision without the safety layer, none with it"
