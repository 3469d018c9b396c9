#!/usr/bin/env bash
# Losses in the soft-board world on real vcan (inside user-mode Linux): a
# drive that stops answering, and a controller that falls silent, each at
# t = 0.4 s of a scenario (MOTORSIM_ARGS adds the simulator's arguments).
#
#   loss.sh BIN_DIR HYCOL ROBOT_YAML MODEL URDF SCENARIO JOINT OUT_DIR
#
# Asserts, for each: the gateway goes SAFE with the right fault latched
# within its timeout (reply: reply_timeout_us; host: host_timeout_us) plus two
# ticks; every drive keeps being commanded (damping, the others with the
# safety torque: all stay in motor mode, the lost one too); and no mesh
# collision over the run.
set -euo pipefail
bin=$1 hycol=$2 robot=$3 model=$4 urdf=$5 scenario=$6 joint=$7 out=$8
source "$(dirname "${BASH_SOURCE[0]}")/world.sh"
mkdir -p "$out"
rm -rf "${out:?}"/*
at=400000 ticks=7000
check() {  # DIR FAULT TIMEOUT_US
  local dir=$1 fault=$2 timeout=$3
  local safe_us
  safe_us=$(sed -n 's/^t=\([0-9]*\) us tick [0-9]*: SAFE.*/\1/p' "$dir/softboard.err" | head -1)
  [[ -n "$safe_us" ]] || fail "$dir: never SAFE"
  grep -q "SAFE faults 0x[0-9a-f]* .*$fault" "$dir/softboard.err" || fail "$dir: SAFE without $fault: $(cat "$dir/softboard.err")"
  (( safe_us <= at + timeout + 200 )) || fail "$dir: SAFE at $safe_us us, later than $at + $timeout + 2 ticks"
  (( safe_us > at )) || fail "$dir: SAFE at $safe_us us, before the loss at $at"
  "$hycol" validate "$robot" --trajectory "$dir/joints.csv" > "$dir/truth.txt" 2>&1 || fail "$dir: the meshes collide"
  grep '^motor ' "$dir/motorsim.txt" > "$dir/motors.txt"
  local active
  active=$(grep -c ': active,' "$dir/motors.txt" || true)
  echo "$dir: SAFE at $safe_us us ($(( safe_us - at )) us after the loss), $fault; $active drives in motor mode; no mesh collision" >&2
  echo "$active"
}
mkdir -p "$out/drive"
start_candump "$out/drive"
END="SAFE" MOTORSIM_ARGS="${MOTORSIM_ARGS:-} --mute $joint@$at" run_world "$bin" "$model" "$urdf" "$scenario" "$ticks" on "$out/drive"
stop_candump
reply_timeout=$(grep -o 'driver_reply_us: [0-9]*' "$(dirname "$robot")/can.yaml" | grep -o '[0-9]*$')
n=$(check "$out/drive" reply_timeout "$reply_timeout")
motors=$(grep -c '^motor ' "$out/drive/motorsim.txt")
# The lost drive too: damped, not stopped (docs/gateway.md).
[[ $n -eq $motors ]] || fail "drives left motor mode after a drive was lost ($n of $motors active)"

mkdir -p "$out/host"
start_candump "$out/host"
END="SAFE" PILOT_ARGS="--stop-at $at" run_world "$bin" "$model" "$urdf" "$scenario" "$ticks" on "$out/host"
stop_candump
host_timeout_ms=$(grep -o 'host_stream_ms: [0-9.]*' "$(dirname "$robot")/can.yaml" | grep -o '[0-9.]*$')
n=$(check "$out/host" host_timeout "$(awk -v m="$host_timeout_ms" 'BEGIN { printf "%d", m * 1000 }')")
[[ $n -eq $motors ]] || fail "drives left motor mode after the host stream stopped ($n of $motors active)"
echo "PASS: a lost drive and a lost host stream each put the gateway in SAFE within its timeout, without a collision"
