#!/usr/bin/env bash
# Linux's slcan.ko against the gateway's ARM binary (docs/qemu-slcan.md),
# inside user-mode Linux with QEMU's UART0 as /dev/ttyS0 and slcand's
# slcan0 on it (tests/e2e/qemu_run.sh ... --slcan ttyS0:slcan0), the
# control line on /dev/ttyS2:
#
#   qemu_slcan_smoke.sh MIT_REPLY OUT_DIR
#
# Asserts: the board says hello; a frame sent with cansend on slcan0 crosses
# slcan.ko and the serial line to the board (the sync that counts it runs
# its tick: the A line); and the frames the gateway writes on UART0 during
# its ticks come out of slcan0 (candump), one per tick. One frame per tick
# each way: more stalls slcan.ko under user-mode Linux's serial driver (the
# e2e runs use hycol-qemu-link on the ttys instead).
set -euo pipefail
reply=$1 out=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
mkdir -p "$out"
ip link show slcan0 > /dev/null || fail "no slcan0 (uml-run.sh --slcan ttyS0:slcan0)"
stty -F /dev/ttyS2 raw -echo
exec 5<> /dev/ttyS2
line() {  # the next control line, or fail after 10 s
  local l
  IFS= read -r -d $'\r' -t 10 l <&5 || fail "no line from the board (waiting for $1)"
  printf '%s' "$l"
}
expect() {  # the next line that starts with $1
  local l
  for _ in $(seq 1 50); do
    l=$(line "$1")
    [[ $l == "$1"* ]] && { printf '%s' "$l"; return 0; }
  done
  fail "no $1 line"
}
candump -L slcan0 > "$out/slcan0.log" &
dump=$!
sleep 0.3
printf '?\r' >&5
hello=$(expect H)
echo "board: $hello"
cansend slcan0 "$reply"
printf 'M1\rY100,1,0\r' >&5
a=$(expect A)
echo "tick 1 after one frame through slcan.ko: $a"
sent=$(cut -d, -f4 <<< "${a#A}")
for t in 2 3 4 5 6 7 8 9 10; do
  printf 'Y%d00,0,0\r' "$t" >&5
  a=$(expect A)
  m0=$(cut -d, -f4 <<< "${a#A}")
  sent=$((sent + m0))
done
sleep 1
kill "$dump" 2>/dev/null || true
wait "$dump" 2>/dev/null || true
printf 'Q\r' >&5
expect F > /dev/null
got=$(grep -c ' slcan0 ' "$out/slcan0.log" || true)
echo "the gateway wrote $sent frames on UART0 in ticks 1-10; candump slcan0 saw $got (the cansend frame included)"
cat "$out/slcan0.log"
(( sent > 0 )) || fail "the gateway wrote no frame on UART0"
(( got >= sent + 1 )) || fail "slcan0 saw $got frames, fewer than the $sent written + the one sent"
echo "PASS: frames cross slcan.ko both ways"
