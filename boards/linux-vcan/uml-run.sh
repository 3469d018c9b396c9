#!/usr/bin/env bash
# Runs a command on real vcan interfaces inside Debian's user-mode Linux: the
# soft-board's tests where the host kernel has no CAN (this machine kind and
# CI; ../shared/NOTES.md). docs/softboard.md.
#
#   boards/linux-vcan/uml-run.sh [--vcan NAME[:fd]]... [--mem SIZE] -- COMMAND [ARG...]
#
# Boots /usr/bin/linux (package user-mode-linux) with the host's root
# filesystem through hostfs (read-write, no image), loads the CAN modules of
# /usr/lib/uml/modules/<version> with insmod (package kmod), creates each
# vcan (MTU 72 with :fd, for CAN FD frames), and runs COMMAND as root in the
# current directory. Its stdout and stderr are this script's, its exit status
# too; 125 when the machine did not come up or the command did not finish.
set -euo pipefail

vcans=()
mem=512M
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vcan) vcans+=("$2"); shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "uml-run.sh: unknown argument '$1' (usage: uml-run.sh [--vcan NAME[:fd]]... -- COMMAND...)" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "uml-run.sh: no command" >&2; exit 2; }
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
timeout 1200 linux "mem=$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw "init=$work/init" \
  con=null con0=fd:0,fd:1 "umid=hycol-$$" quiet < /dev/null > "$work/console" 2>&1 || true
[[ -f "$work/out" ]] && cat "$work/out"
[[ -f "$work/err" ]] && cat "$work/err" >&2
if [[ ! -f "$work/status" ]]; then
  echo "uml-run.sh: the command did not finish inside user-mode Linux; console:" >&2
  tail -20 "$work/console" >&2
  exit 125
fi
exit "$(cat "$work/status")"
