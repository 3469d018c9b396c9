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
mkdir -p "$out"
rm -rf "${out:?}"/*
fail() { echo "FAIL: $*" >&2; exit 1; }

candump -L vcan0 vcan1 vcanh > "$out/traffic.log" &
dump=$!
listening() { for i in vcan0 vcan1 vcanh; do grep -q " $i 7FF#" "$out/traffic.log" || return 1; done; }
for _ in $(seq 1 200); do
  for i in vcan0 vcan1 vcanh; do cansend $i 7FF#; done
  listening && break
  sleep 0.05
done
listening || fail "candump did not start"

mkfifo "$out/pilot.clock" "$out/pilot.ack" "$out/board.clock" "$out/board.ack"
"$bin/hycol-pilot" --model "$model" --scenario "$scenario" --bus host=vcanh --clock 3 --ack 4 --csv "$out/pilot.csv" \
  3< "$out/pilot.clock" 4> "$out/pilot.ack" > "$out/pilot.txt" 2> "$out/pilot.err" &
pilot=$!
"$bin/hycol-softboard" --model "$model" --bus can0=vcan0 --bus can1=vcan1 --bus host=vcanh --clock 3 --ack 4 \
  3< "$out/board.clock" 4> "$out/board.ack" > "$out/softboard.txt" 2> "$out/softboard.err" &
board=$!
"$bin/hycol-motorsim" --model "$model" --urdf "$urdf" --bus can0=vcan0 --bus can1=vcan1 --ticks "$ticks" \
  --csv "$out/joints.csv" --clock-out 5 --ack-in 6 --clock-out 7 --ack-in 8 \
  5> "$out/pilot.clock" 6< "$out/pilot.ack" 7> "$out/board.clock" 8< "$out/board.ack" \
  > "$out/motorsim.txt" 2> "$out/motorsim.err" || fail "hycol-motorsim: $(cat "$out/motorsim.err")"
wait "$board" || fail "hycol-softboard exited with $? ($(cat "$out/softboard.err"))"
wait "$pilot" || fail "hycol-pilot exited with $? ($(cat "$out/pilot.err"))"
sleep 0.3
kill "$dump" 2>/dev/null || true
wait "$dump" 2>/dev/null || true
cat "$out/pilot.txt" "$out/pilot.err" "$out/softboard.txt" "$out/motorsim.txt"

grep -q "^softboard $model: $ticks ticks, state ARMED, faults latched 0x000" "$out/softboard.txt" ||
  fail "the gateway did not end ARMED without a fault"
armed_us=$(sed -n 's/^t=\([0-9]*\) us: gateway ARMED.*/\1/p' "$out/pilot.err" | head -1)
[[ -n "$armed_us" && $armed_us -le 150000 ]] || fail "armed at ${armed_us:-never} us (0.15 s at most)"
# The scenario's last waypoint against where the simulator's joints ended.
last=$(grep -E '^\s*- \{t:' "$scenario" | tail -1 | sed 's/.*q: \[\(.*\)\]}.*/\1/' | tr -d ' ')
IFS=, read -r -a target <<< "$last"
grep '^motor ' "$out/motorsim.txt" > "$out/motors.txt"
while read -r line; do
  j=$(sed -n 's/^motor \([0-9]*\) .*/\1/p' <<< "$line")
  q=$(sed -n 's/.* q \([-0-9.]*\) rad.*/\1/p' <<< "$line")
  awk -v q="$q" -v t="${target[$j]}" -v tol="$tolerance" 'BEGIN { d = q - t; if (d < 0) d = -d; exit !(d <= tol) }' ||
    fail "joint $j ended at $q rad, the scenario's ${target[$j]} rad, beyond $tolerance: $line"
done < "$out/motors.txt"
echo "PASS: armed at $armed_us us, ARMED without a fault for $ticks ticks, every joint within $tolerance rad of its target"
