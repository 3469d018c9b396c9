#!/usr/bin/env bash
# The soft-board and hycol-motorsim on real vcan interfaces (inside
# user-mode Linux: tests/e2e/CMakeLists.txt). The simulator owns the clock:
# 3,000 ticks (0.3 s) of simulated time, the robot's dynamics on MuJoCo, its
# drives answering every command. No controller: the gateway waits for one
# (WAIT_DRIVERS), commanding every motor as in SAFE (damping with the safety
# torque) once its drive has answered.
#
#   motorsim_drives.sh SOFTBOARD MOTORSIM MODEL URDF OUT_DIR
#
# Asserts: no fault latched; every drive active (MIT: motor mode entered)
# and commanded at >= 90 % of the bus plan's rate; every command answered;
# the traffic logged by candump -L in OUT_DIR/traffic.log.
set -euo pipefail
softboard=$1 motorsim=$2 model=$3 urdf=$4 out=$5
ticks=3000
mkdir -p "$out"
rm -f "$out"/{traffic.log,clock,ack,softboard.txt,softboard.err,motorsim.txt,motorsim.err,joints.csv}
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"

start_candump "$out"

mkfifo "$out/clock" "$out/ack"
"$softboard" --model "$model" --bus can0=vcan0 --bus can1=vcan1 --bus host=vcanh --clock 3 --ack 4 \
  3< "$out/clock" 4> "$out/ack" > "$out/softboard.txt" 2> "$out/softboard.err" &
board=$!
"$motorsim" --model "$model" --urdf "$urdf" --bus can0=vcan0 --bus can1=vcan1 --clock-out 5 --ack-in 6 \
  --ticks $ticks --csv "$out/joints.csv" 5> "$out/clock" 6< "$out/ack" > "$out/motorsim.txt" 2> "$out/motorsim.err" &
sim=$!
wait "$sim" || fail "hycol-motorsim exited with $? ($(cat "$out/motorsim.err"))"
wait "$board" || fail "hycol-softboard exited with $? ($(cat "$out/softboard.err"))"
stop_candump
cat "$out/softboard.txt" "$out/motorsim.txt"

grep -q "^softboard $model: $ticks ticks, state WAIT_DRIVERS, faults latched 0x000" "$out/softboard.txt" ||
  fail "the soft-board did not run $ticks ticks in WAIT_DRIVERS without a fault"
served=$(sed -n 's/.* \([0-9]*\) commands served, \([0-9]*\) replies/\1 \2/p' "$out/motorsim.txt")
read -r commands replies <<< "$served"
[[ $commands -gt 0 && $replies -eq $commands ]] || fail "$commands commands, $replies replies: every command answers"
# The bus plan's rate per motor (hycol busplan): the slowest motor must reach 90 % of it over the run.
case "$model" in
  hookquad) plan_hz=533 ;;
  solo12) plan_hz=594 ;;
  *) fail "no bus plan for $model" ;;
esac
need=$(( plan_hz * ticks / 10000 * 9 / 10 ))
grep '^motor ' "$out/motorsim.txt" > "$out/motors.txt"  # (no /dev/fd for <(...) inside user-mode Linux)
[[ $(wc -l < "$out/motors.txt") -gt 0 ]] || fail "no motor in the simulator's report"
while read -r line; do
  mode=$(sed -n 's/^motor [0-9]* ([^)]*): \([a-z-]*\), .*/\1/p' <<< "$line")
  n=$(sed -n 's/.*: [a-z-]*, \([0-9]*\) commands.*/\1/p' <<< "$line")
  [[ "$mode" == active ]] || fail "not active: $line"
  [[ $n -ge $need ]] || fail "$n commands, fewer than 90 % of the plan's $(( plan_hz * ticks / 10000 )): $line"
done < "$out/motors.txt"
echo "PASS: $commands commands answered; every drive active at >= $need commands in $ticks ticks"
