#!/usr/bin/env bash
# The e2e-qemu runs (docs/qemu-slcan.md): the gateway's ARM binary under
# qemu-system-arm on this machine, its three UARTs handed to user-mode Linux
# as serial lines (/dev/ttyS0..2 inside), then COMMAND inside user-mode
# Linux (boards/linux-vcan/uml-run.sh; UML_RUN_ARGs such as --slcan go to
# it).
#
#   qemu_run.sh ELF SERIAL_EXEC OUT_DIR [UML_RUN_ARG...] -- COMMAND [ARG...]
#
# QEMU: mps2-an386 (Cortex-M4F), -icount shift=0,sleep=off (instructions
# counted exactly; no timer runs while the board idles), its semihosting
# output in OUT_DIR/qemu.txt. Exit status: COMMAND's; 125 when QEMU or the
# machine did not come up.
set -euo pipefail
[[ $# -ge 4 ]] || { echo "usage: qemu_run.sh ELF SERIAL_EXEC OUT_DIR [UML_RUN_ARG...] -- COMMAND..." >&2; exit 2; }
elf=$1 serial_exec=$2 out=$3
shift 3
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
[[ -f "$elf" ]] || { echo "qemu_run.sh: no ARM image $elf: build the cortex-m4f preset first (boards/qemu-mps2/check.sh build/host)" >&2; exit 125; }
[[ -x "$serial_exec" ]] || { echo "qemu_run.sh: no $serial_exec (the host build's hycol-serial-exec)" >&2; exit 125; }
command -v qemu-system-arm >/dev/null || { echo "qemu_run.sh: qemu-system-arm missing: apt-get install qemu-system-arm" >&2; exit 125; }
mkdir -p "$out"
socks=$(mktemp -d "${TMPDIR:-/tmp}/hycol-qemu.XXXXXX")
qemu_pid=
cleanup() {
  [[ -n "$qemu_pid" ]] && kill "$qemu_pid" 2>/dev/null && wait "$qemu_pid" 2>/dev/null
  rm -rf "$socks"
}
trap cleanup EXIT
chardevs=()
for n in 0 1 2; do
  chardevs+=(-chardev "socket,id=uart$n,path=$socks/uart$n.sock,server=on,wait=off" -serial "chardev:uart$n")
done
qemu-system-arm -M mps2-an386 -display none -monitor none -semihosting -icount shift=0,sleep=off \
  "${chardevs[@]}" -kernel "$elf" > "$out/qemu.txt" 2>&1 &
qemu_pid=$!
for _ in $(seq 1 100); do
  [[ -S "$socks/uart2.sock" ]] && break
  kill -0 "$qemu_pid" 2>/dev/null || { echo "qemu_run.sh: QEMU exited: $(tail -3 "$out/qemu.txt")" >&2; exit 125; }
  sleep 0.1
done
[[ -S "$socks/uart2.sock" ]] || { echo "qemu_run.sh: QEMU's serial sockets did not appear" >&2; exit 125; }
set +e
HYCOL_SERIAL_EXEC=$serial_exec "$root/boards/linux-vcan/uml-run.sh" \
  --serial "$socks/uart0.sock" --serial "$socks/uart1.sock" --serial "$socks/uart2.sock" "$@"
status=$?
set -e
exit $status
