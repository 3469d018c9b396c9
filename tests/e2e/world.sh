# Sourced by the e2e scripts: the soft-board world on vcan0, vcan1 (motor
# buses) and vcanh (host bus, the gateway's side), inside user-mode Linux.
# hycol-motorsim models every bus as a wire with bit times: the motor buses
# between the soft-board and its drives, the host bus between vcanp (the
# pilot's side) and vcanh (--bridge).
#
#   start_candump OUT            candump -L of the three buses into OUT/traffic.log, once it listens
#   stop_candump
#   run_world BIN MODEL URDF SCENARIO TICKS SAFETY OUT
#       hycol-motorsim (the clock), hycol-pilot (SCENARIO), hycol-softboard
#       (--safety SAFETY) for TICKS ticks; their outputs and CSVs in OUT:
#       joints.csv (hycol-motorsim), pilot.csv and telemetry.csv (hycol-pilot),
#       softboard.csv (hycol-softboard: safety torques and the model's
#       closest pairs per ms).
#       MOTORSIM_ARGS / PILOT_ARGS add arguments; PLAN (a `hycol busplan
#       --json` file) puts the plan's loads and rates beside the measured
#       ones in motorsim.txt; END (default "ARMED, faults latched 0x000") is
#       the soft-board's expected final line.
#       BOARD=qemu: the gateway is the ARM binary under QEMU instead
#       (docs/qemu-slcan.md): hycol-qemu-link takes the soft-board's place,
#       forwarding vcan0/vcan1 to the SLCAN lines /dev/ttyS0 and /dev/ttyS1
#       and vcanh to the control line QEMU_CONTROL (default /dev/ttyS2);
#       its outputs keep the
#       soft-board's names (softboard.txt, .err, .csv; instructions.txt the
#       ARM's instructions per tick).
#   check_bus_plan MOTORSIM_TXT  every bus's load within the plan's budget and
#       every motor at >= 90 % of the plan's rate (hycol-motorsim's report of
#       a run with PLAN set)

fail() { echo "FAIL: $*" >&2; exit 1; }

check_bus_plan() {
  local report=$1 line share
  grep -q '^bus .*; plan ' "$report" || fail "$report: no bus with its plan"
  while read -r line; do
    awk '{ for (i = 1; i <= NF; ++i) { if ($i == "load") load = $(i + 1); if ($i == "budget") budget = $(i + 1) } }
         END { sub("%.*", "", load); sub("%.*", "", budget); exit !(budget != "" && load + 0 <= budget + 0) }' <<< "$line" ||
      fail "a bus beyond the plan's load budget (or without a plan): $line"
  done <<< "$(grep '^bus .* load ' "$report")"
  grep -q '^motor ' "$report" || fail "$report: no motor"
  ! grep -q 'frames not delivered' "$report" || grep -q '; 0 frames not delivered' "$report" ||
    fail "$report: the host bus's bridge could not deliver every frame"
  while read -r line; do
    share=$(sed -n 's/.*(plan [0-9.]* Hz, \([0-9.]*\)%).*/\1/p' <<< "$line")
    [[ -n "$share" ]] && awk -v s="$share" 'BEGIN { exit !(s >= 90) }' || fail "below 90 % of the plan's rate: $line"
  done <<< "$(grep '^motor ' "$report")"
}

start_candump() {
  local out=$1
  candump -L vcan0 vcan1 vcanh > "$out/traffic.log" &
  dump=$!
  listening() { for i in vcan0 vcan1 vcanh; do grep -q " $i 7FF#" "$out/traffic.log" || return 1; done; }
  for _ in $(seq 1 200); do
    for i in vcan0 vcan1 vcanh; do cansend $i 7FF#; done
    listening && return 0
    sleep 0.05
  done
  fail "candump did not start"
}

stop_candump() {
  sleep 0.3
  kill "$dump" 2>/dev/null || true
  wait "$dump" 2>/dev/null || true
}

run_world() {
  local bin=$1 model=$2 urdf=$3 scenario=$4 ticks=$5 safety=$6 out=$7
  mkdir -p "$out"
  rm -f "$out"/*.clock "$out"/*.ack
  mkfifo "$out/pilot.clock" "$out/pilot.ack" "$out/board.clock" "$out/board.ack"
  # shellcheck disable=SC2086
  "$bin/hycol-pilot" --model "$model" --scenario "$scenario" --bus host=vcanp --clock 3 --ack 4 --csv "$out/pilot.csv" \
    --telemetry "$out/telemetry.csv" ${PILOT_ARGS:-} \
    3< "$out/pilot.clock" 4> "$out/pilot.ack" > "$out/pilot.txt" 2> "$out/pilot.err" &
  local pilot=$!
  local prefix=softboard board_cmd=("$bin/hycol-softboard" --model "$model" --bus can0=vcan0 --bus can1=vcan1 --bus host=vcanh)
  if [[ ${BOARD:-softboard} == qemu ]]; then
    prefix=qemu-link
    board_cmd=("$bin/hycol-qemu-link" --model "$model" --bus can0=vcan0:/dev/ttyS0 --bus can1=vcan1:/dev/ttyS1 --bus host=vcanh
      --control "${QEMU_CONTROL:-/dev/ttyS2}" --instructions "$out/instructions.txt")
  fi
  "${board_cmd[@]}" --clock 3 --ack 4 --safety "$safety" --csv "$out/softboard.csv" \
    3< "$out/board.clock" 4> "$out/board.ack" > "$out/softboard.txt" 2> "$out/softboard.err" &
  local board=$!
  local plan=()
  [[ -n "${PLAN:-}" ]] && plan=(--plan "$PLAN")
  "$bin/hycol-motorsim" --model "$model" --urdf "$urdf" --bus can0=vcan0 --bus can1=vcan1 --bridge host=vcanp,vcanh \
    "${plan[@]}" --ticks "$ticks" --csv "$out/joints.csv" --clock-out 5 --ack-in 6 --clock-out 7 --ack-in 8 ${MOTORSIM_ARGS:-} \
    5> "$out/pilot.clock" 6< "$out/pilot.ack" 7> "$out/board.clock" 8< "$out/board.ack" \
    > "$out/motorsim.txt" 2> "$out/motorsim.err" || fail "hycol-motorsim: $(cat "$out/motorsim.err")"
  wait "$board" || fail "${board_cmd[0]##*/} exited with $? ($(cat "$out/softboard.err"))"
  wait "$pilot" || fail "hycol-pilot exited with $? ($(cat "$out/pilot.err"))"
  rm -f "$out"/*.clock "$out"/*.ack
  local end=${END:-"ARMED, faults latched 0x000"}
  grep -q "^$prefix $model: $ticks ticks, state $end" "$out/softboard.txt" ||
    fail "safety $safety: the gateway did not end '$end': $(head -1 "$out/softboard.txt")"
}
