#!/usr/bin/env bash
# The soft-board and hycol-motorsim on real vcan interfaces (inside
# user-mode Linux: tests/e2e/CMakeLists.txt). The simulator owns the clock:
# 3,000 ticks (0.3 s) of simulated time, the robot's dynamics on MuJoCo, its
# drives answering every command. No controller: the gateway waits for one
# (WAIT_DRIVERS), commanding every motor as in SAFE (damping with the safety
# torque) once its drive has answered.
#
# The motor buses are simulated wires (hycol-motorsim's wire.hpp): one frame
# at a time for its bit time, lowest identifier first.
#
#   motorsim_drives.sh SOFTBOARD MOTORSIM HYCOL ROBOT_YAML MODEL URDF OUT_DIR
#
# Asserts: no fault latched; every drive active (MIT: motor mode entered)
# and commanded at >= 90 % of the bus plan's rate (`hycol busplan`); each
# motor bus's load within the plan's load budget; every command answered
# (its reply delivered, or on the wire when the run ends); the traffic logged
# by candump -L in OUT_DIR/traffic.log.
set -euo pipefail
softboard=$1 motorsim=$2 hycol=$3 robot=$4 model=$5 urdf=$6 out=$7
ticks=3000
mkdir -p "$out"
rm -f "$out"/{traffic.log,clock,ack,softboard.txt,softboard.err,motorsim.txt,motorsim.err,joints.csv,plan.json}
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"
"$hycol" busplan "$robot" --json > "$out/plan.json" || fail "hycol busplan $robot failed"

start_candump "$out"

mkfifo "$out/clock" "$out/ack"
"$softboard" --model "$model" --bus can0=vcan0 --bus can1=vcan1 --bus host=vcanh --clock 3 --ack 4 \
  3< "$out/clock" 4> "$out/ack" > "$out/softboard.txt" 2> "$out/softboard.err" &
board=$!
"$motorsim" --model "$model" --urdf "$urdf" --bus can0=vcan0 --bus can1=vcan1 --clock-out 5 --ack-in 6 \
  --ticks $ticks --csv "$out/joints.csv" --plan "$out/plan.json" 5> "$out/clock" 6< "$out/ack" > "$out/motorsim.txt" 2> "$out/motorsim.err" &
sim=$!
wait "$sim" || fail "hycol-motorsim exited with $? ($(cat "$out/motorsim.err"))"
wait "$board" || fail "hycol-softboard exited with $? ($(cat "$out/softboard.err"))"
stop_candump
cat "$out/softboard.txt" "$out/motorsim.txt"

grep -q "^softboard $model: $ticks ticks, state WAIT_DRIVERS, faults latched 0x000" "$out/softboard.txt" ||
  fail "the soft-board did not run $ticks ticks in WAIT_DRIVERS without a fault"
served=$(sed -n 's/.* \([0-9]*\) commands served, \([0-9]*\) replies, \([0-9]*\) on the wire at the end/\1 \2 \3/p' \
  "$out/motorsim.txt")
read -r commands replies in_flight <<< "$served"
[[ $commands -gt 0 && $(( replies + in_flight )) -eq $commands ]] ||
  fail "$commands commands, $replies replies + $in_flight on the wire: every command answers"
# Each bus within the plan's load budget, every motor at >= 90 % of its rate, in motor mode.
check_bus_plan "$out/motorsim.txt"
grep '^motor ' "$out/motorsim.txt" > "$out/motors.txt"  # (no /dev/fd for <(...) inside user-mode Linux)
while read -r line; do
  [[ "$(sed -n 's/^motor [0-9]* ([^)]*): \([a-z-]*\), .*/\1/p' <<< "$line")" == active ]] || fail "not active: $line"
done < "$out/motors.txt"
echo "PASS: $commands commands answered; every drive active at >= 90 % of the plan's rate; every bus within its budget"
