#!/usr/bin/env bash
# Runs a command on real vcan interfaces inside Debian's user-mode Linux: the
# soft-board's tests where the host kernel has no CAN (this machine kind and
# CI; ../shared/NOTES.md). docs/softboard.md.
#
#   boards/linux-vcan/uml-run.sh [--vcan NAME[:fd]]... [--mem SIZE] [--serial SOCKET]...
#                                [--serial-exec PATH] [--slcan TTY:IFACE]... -- COMMAND [ARG...]
#
# Boots /usr/bin/linux (package user-mode-linux) with the host's root
# filesystem through hostfs (read-write, no image), loads the CAN modules of
# /usr/lib/uml/modules/<version> with insmod (package kmod), creates each
# vcan (MTU 72 with :fd, for CAN FD frames), and runs COMMAND as root in the
# current directory. Its stdout and stderr are this script's, its exit status
# too; 125 when the machine did not come up or the command did not finish.
#
# The QEMU board's lines (docs/qemu-slcan.md): each --serial SOCKET (a unix
# socket, QEMU's chardev server) becomes a serial line, the n-th /dev/ttyS(n-1)
# inside, through hycol-serial-exec (--serial-exec PATH, else
# $HYCOL_SERIAL_EXEC, else on PATH), which connects to the sockets and runs
# the machine with them on fds 3, 4, ...; each --slcan TTY:IFACE attaches
# Linux's slcan to /dev/TTY as IFACE (slcand -o -c -s8, txqueuelen 1000, up)
# before COMMAND runs (package can-utils).
set -euo pipefail

vcans=()
mem=512M
serials=()
slcans=()
serial_exec=${HYCOL_SERIAL_EXEC:-}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vcan) vcans+=("$2"); shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --serial) [[ $# -ge 2 && -n "$2" ]] || { echo "uml-run.sh: --serial: a unix socket path" >&2; exit 2; }
      serials+=("$2"); shift 2 ;;
    --serial-exec) [[ $# -ge 2 && -n "$2" ]] || { echo "uml-run.sh: --serial-exec: a path" >&2; exit 2; }
      serial_exec=$2; shift 2 ;;
    --slcan) [[ $# -ge 2 && "$2" =~ ^[A-Za-z0-9]+:[A-Za-z0-9_.-]+$ ]] ||
        { echo "uml-run.sh: --slcan: TTY:IFACE (ttyS0:slcan0)" >&2; exit 2; }
      slcans+=("$2"); shift 2 ;;
    --) shift; break ;;
    *) echo "uml-run.sh: unknown argument '$1' (usage: uml-run.sh [--vcan NAME[:fd]]... -- COMMAND...)" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "uml-run.sh: no command" >&2; exit 2; }
serial_args=()
if [[ ${#serials[@]} -gt 0 ]]; then
  [[ -n "$serial_exec" ]] || serial_exec=$(command -v hycol-serial-exec || true)
  [[ -n "$serial_exec" && -x "$serial_exec" ]] ||
    { echo "uml-run.sh: --serial needs hycol-serial-exec (--serial-exec PATH or HYCOL_SERIAL_EXEC)" >&2; exit 2; }
  serial_args=(ssl=null)
  for i in "${!serials[@]}"; do serial_args+=("ssl$i=fd:$((3 + i))"); done
fi
if [[ ${#slcans[@]} -gt 0 ]]; then
  command -v slcand >/dev/null || { echo "uml-run.sh: slcand missing: apt-get install can-utils" >&2; exit 125; }
fi
command -v linux >/dev/null || { echo "uml-run.sh: /usr/bin/linux missing: apt-get install user-mode-linux kmod" >&2; exit 125; }
command -v insmod >/dev/null || { echo "uml-run.sh: insmod missing: apt-get install kmod" >&2; exit 125; }
modules=(/usr/lib/uml/modules/*/kernel)
[[ -d "${modules[0]}" ]] || { echo "uml-run.sh: no UML kernel modules under /usr/lib/uml/modules" >&2; exit 125; }

work=$(mktemp -d "${TMPDIR:-/tmp}/hycol-uml.XXXXXX")
trap 'rm -rf "$work"' EXIT
{
  echo '#!/bin/sh'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  echo 'mount -t proc proc /proc; mount -t sysfs sys /sys'
  echo "M=${modules[0]}"
  echo 'for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do'
  echo "  insmod \$M/\$m || { echo \"uml-run.sh: insmod \$m failed\" >> $work/err; halt -f -p; }"
  echo 'done'
  if [[ ${#serials[@]} -gt 0 || ${#slcans[@]} -gt 0 ]]; then
    echo "grep -q '^[^ ]* /dev ' /proc/mounts || mount -t devtmpfs devtmpfs /dev"
  fi
  if [[ ${#slcans[@]} -gt 0 ]]; then
    echo "insmod \$M/drivers/net/can/slcan/slcan.ko || { echo \"uml-run.sh: insmod slcan.ko failed\" >> $work/err; halt -f -p; }"
    for s in "${slcans[@]}"; do
      tty=${s%%:*} iface=${s#*:}
      printf 'slcand -o -c -s8 /dev/%s %s || { echo "uml-run.sh: slcand /dev/%s %s failed" >> %s/err; halt -f -p; }\n' \
        "$tty" "$iface" "$tty" "$iface" "$work"
      printf 'n=0; until [ -e /sys/class/net/%s ]; do n=$((n + 1)); [ $n -le 200 ] || { echo "uml-run.sh: %s did not appear" >> %s/err; halt -f -p; }; sleep 0.05; done\n' \
        "$iface" "$iface" "$work"
      printf 'ip link set %s txqueuelen 1000\n' "$iface"
      printf 'ip link set up %s\n' "$iface"
    done
  fi
  for v in "${vcans[@]}"; do
    name=${v%%:*}
    printf 'ip link add dev %q type vcan\n' "$name"
    [[ "$v" == *:fd ]] && printf 'ip link set %q mtu 72\n' "$name"
    printf 'ip link set up %q\n' "$name"
  done
  printf 'cd %q\n' "$PWD"
  printf '%q ' "$@"
  echo "> $work/out 2> $work/err < /dev/null"
  echo "echo \$? > $work/status"
  echo 'halt -f -p'
} > "$work/init"
chmod +x "$work/init"

# umid: several machines may run at once (ctest -j).
launch=()
[[ ${#serials[@]} -gt 0 ]] && launch=("$serial_exec" "${serials[@]}" --)
timeout 1200 "${launch[@]}" linux "mem=$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw "init=$work/init" \
  con=null con0=fd:0,fd:1 "${serial_args[@]}" "umid=hycol-$$" quiet < /dev/null > "$work/console" 2>&1 || true
[[ -f "$work/out" ]] && cat "$work/out"
[[ -f "$work/err" ]] && cat "$work/err" >&2
if [[ ! -f "$work/status" ]]; then
  echo "uml-run.sh: the command did not finish inside user-mode Linux; console:" >&2
  tail -20 "$work/console" >&2
  exit 125
fi
exit "$(cat "$work/status")"
