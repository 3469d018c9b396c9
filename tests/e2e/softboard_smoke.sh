#!/usr/bin/env bash
# The soft-board on real vcan interfaces with can-utils as its peers (runs
# inside user-mode Linux: tests/e2e/CMakeLists.txt, boards/linux-vcan/uml-run.sh).
#
#   softboard_smoke.sh SOFTBOARD MODEL OUT_DIR
#
# No motor driver answers: the gateway must boot, stay in WAIT_DRIVERS (an
# arm request is refused while no driver has answered), send every motor its
# protocol's stop at the bus plan's rate, answer the host with state frames,
# and take a host command frame sent by cansend (its sequence number comes
# back in the state frames). Simulated time: 400 ticks of 100 µs, released
# through a pipe; the traffic is logged by candump -L into
# OUT_DIR/traffic.log, which canplayer then replays onto the same buses
# (recorded again into OUT_DIR/replay.log: the same frames, in order on
# each interface).
set -euo pipefail
softboard=$1 model=$2 out=$3
mkdir -p "$out"
rm -f "$out"/{traffic.log,replay.log,ack.txt,softboard.txt,softboard.err,clock}
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"

start_candump "$out"
mkfifo "$out/clock"
"$softboard" --model "$model" --bus can0=vcan0 --bus can1=vcan1 --bus host=vcanh --clock 3 --ack 4 \
  3< "$out/clock" 4> "$out/ack.txt" > "$out/softboard.txt" 2> "$out/softboard.err" &
board=$!
exec 5> "$out/clock"

wait_acks() {  # until the soft-board has finished tick $1
  for _ in $(seq 1 600); do
    [[ -s "$out/ack.txt" && $(wc -l < "$out/ack.txt") -ge $1 ]] && return 0
    sleep 0.05
  done
  fail "the soft-board did not finish tick $1 (ack.txt: $(wc -l < "$out/ack.txt") lines)"
}

seq 0 100 19900 >&5      # ticks 1..200: t = 0 .. 19.9 ms
wait_acks 200
# The controller asks to arm: first joint 0, sequence 0x42, flags ARM, 6
# joints, every value 0 (a valid command). 64 bytes, CAN FD with BRS.
cansend vcanh "010##1"00420106$(printf '00%.0s' $(seq 1 60))
# vcan delivers synchronously: the frame is in the soft-board's socket now.
seq 20000 100 39900 >&5  # ticks 201..400
wait_acks 400
exec 5>&-
wait "$board" || fail "the soft-board exited with $? ($(cat "$out/softboard.err"))"
stop_candump

cat "$out/softboard.txt"
grep -q "400 ticks, state WAIT_DRIVERS" "$out/softboard.txt" || fail "not 400 ticks in WAIT_DRIVERS"
# candump -L lines: (time) iface id#data or id##<flags><data> for FD.
state_frames=$(grep -c ' vcanh 020##' "$out/traffic.log" || true)
# The state rate (the host's rate_hz, 1 kHz) in two frames: 80 in 40 ms.
[[ $state_frames -ge 76 && $state_frames -le 82 ]] || fail "$state_frames host state frames in 400 ticks (80 expected)"
# Data byte 1 is the gateway state (1: WAIT_DRIVERS), byte 3 the last command's sequence.
grep ' vcanh 020##' "$out/traffic.log" | awk '{split($3, f, "##"); d = substr(f[2], 2); print substr(d, 3, 2)}' \
  | sort -u | tr '\n' ' ' | grep -qx '01 ' || fail "a state frame not in WAIT_DRIVERS"
echoed=$(grep ' vcanh 020##' "$out/traffic.log" | awk '{split($3, f, "##"); print substr(substr(f[2], 2), 7, 2)}' | grep -c '^42$' || true)
[[ $echoed -ge 36 ]] || fail "the host command's sequence 0x42 came back in $echoed state frames (~40 after it)"
case "$model" in
  hookquad) stop='FFFFFFFFFFFFFFFD' ;;  # MIT: exit motor mode, classic frames to ids 1..6
  solo12) stop='' ;;                    # moteus: mode 0 (stopped) with the query
  *) fail "no expectation for model $model" ;;
esac
for bus in vcan0 vcan1; do
  frames=$(grep " $bus " "$out/traffic.log" | grep -vc ' 7FF#' || true)
  # The bus plan: 6 motors at ~533 Hz (hookquad) / ~594 Hz (Solo-12) each, ~128-143 frames in 40 ms.
  [[ $frames -ge 110 ]] || fail "$frames motor frames on $bus in 400 ticks"
  if [[ -n "$stop" ]]; then
    others=$(grep " $bus " "$out/traffic.log" | grep -v ' 7FF#' | grep -vc "#$stop\$" || true)
    [[ $others -eq 0 ]] || fail "$others frames on $bus are not the MIT stop"
    for id in 001 002 003 004 005 006; do
      grep -q " $bus $id#$stop\$" "$out/traffic.log" || fail "motor $id on $bus never got its stop"
    done
  else
    # moteus stop: 01 00 00 (write mode int8, stopped) then the query 14 04 00 13 0d, padded with 50.
    others=$(grep " $bus " "$out/traffic.log" | grep -v ' 7FF#' | grep -vc '##.010000140400130D' || true)
    [[ $others -eq 0 ]] || fail "$others frames on $bus are not the moteus stop"
  fi
done
# The log replays: canplayer sends every frame again on the interface it
# names (no soft-board running now), candump records them.
frames_of() { grep -v ' 7FF#' "$1" | awk '{ print $2, $3 }' | sort -s -k1,1; }  # per interface, in order
frames_of "$out/traffic.log" > "$out/traffic.frames"
mkdir -p "$out/replay"
start_candump "$out/replay"
canplayer -t -I "$out/traffic.log" || fail "canplayer could not replay $out/traffic.log"
stop_candump
mv "$out/replay/traffic.log" "$out/replay.log"
rmdir "$out/replay"
frames_of "$out/replay.log" > "$out/replay.frames"
cmp -s "$out/traffic.frames" "$out/replay.frames" ||
  fail "the replay differs from the log ($(wc -l < "$out/traffic.frames") frames logged, $(wc -l < "$out/replay.frames") replayed)"
echo "PASS: $state_frames state frames, $echoed echoing sequence 0x42; motor stops on vcan0 and vcan1; the log replayed ($(wc -l < "$out/replay.frames") frames)"
