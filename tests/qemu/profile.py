#!/usr/bin/env python3
"""Where the instructions of one model evaluation go, per function.

    profile.py --machine mps2-an386 --elf hycol-profile-solo12.elf \
        --phases f32-typical,f32-worst --evaluations 64 [--top 25]

Runs the profiling program (tests/qemu/profile_main.c) under qemu-system-arm
with `-d in_asm,exec,nochain` (every executed translation block logged, and
each block's instructions when it is translated), cuts the trace into the
phases marked by the program's calls of profile_mark() (leaving out what
runs between its calls of profile_pause() and profile_resume(), if it has
them), and prints, per
phase, the instructions per evaluation spent in each function (the
function's own instructions, callees excluded) next to the total. The
totals agree with the SysTick counts of golden_runner.c to within the call
overhead; the per-function split is exact up to blocks left early (faults,
semihosting), which the evaluation does not do.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

IN_RE = re.compile(r"^IN: ?(.*)$")
INSN_RE = re.compile(r"^0x([0-9a-f]{8}):")
TRACE_RE = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] ?(.*)$")


def locate(addr2line, elf, addresses):
    """address -> (symbol, innermost function, file:line) with addr2line -f -i."""
    result = {}
    if not addresses:
        return result
    # addr2line -a prints each queried address, then one (function, file:line)
    # pair per inlining level, innermost first.
    query = "".join(f"0x{a:x}\n" for a in addresses)
    out = subprocess.run([addr2line, "-a", "-f", "-i", "-C", "-e", elf], input=query.encode(),
                         stdout=subprocess.PIPE, check=True).stdout.decode(errors="replace").splitlines()
    answers = {}
    current = None
    i = 0
    while i < len(out):
        line = out[i]
        if re.fullmatch(r"0x[0-9a-f]+", line):
            current = int(line, 16)
            answers[current] = []
            i += 1
            continue
        if current is not None and i + 1 < len(out):
            answers[current].append((line, out[i + 1]))
        i += 2
    for a in addresses:
        frames = answers.get(a) or [(f"0x{a:08x}", "??:0")]
        loc = frames[0][1].split(" (discriminator")[0]
        if ":" in loc:
            loc = os.path.basename(loc.rsplit(":", 1)[0]) + ":" + loc.rsplit(":", 1)[1]
        result[a] = (frames[-1][0], frames[0][0], f"{loc} ({frames[0][0]})")
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--phases", required=True, help="names of the marked phases, in order, comma-separated")
    ap.add_argument("--evaluations", required=True,
                    help="evaluations (or ticks) per phase: one number for every phase, or one per phase, comma-separated")
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--keep-log", help="keep the QEMU trace in this file")
    ap.add_argument("--skip-call", metavar="CALLEE@CALLER",
                    help="leave out every call of CALLEE made from CALLER (its callees too): from CALLEE's entry "
                         "to the next block of CALLER (the gateway's profile without its model: "
                         "hycol_evaluate_f32@hycol_gw_tick)")
    ap.add_argument("--addr2line", default="arm-none-eabi-addr2line")
    args = ap.parse_args()
    phases = args.phases.split(",")
    counts = [int(n) for n in args.evaluations.split(",")]
    if len(counts) == 1:
        counts *= len(phases)
    if len(counts) != len(phases):
        ap.error("--evaluations: one number, or one per phase")

    fd, log = tempfile.mkstemp(prefix="hycol-profile-", suffix=".log")
    os.close(fd)
    try:
        cmd = [args.qemu, "-M", args.machine, "-nographic", "-semihosting", "-d", "in_asm,exec,nochain",
               "-D", log, "-kernel", args.elf]
        run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
        if run.returncode != 0:
            sys.stdout.write(run.stdout.decode(errors="replace"))
            print(f"profile.py: the program exited with {run.returncode}", file=sys.stderr)
            return 1
        blocks = {}      # block start pc -> tuple of instruction addresses (latest translation)
        per_phase = [collections.Counter() for _ in phases]  # (pc, addresses) -> executions
        marks = 0
        current = None
        paused = False  # between profile_pause() and profile_resume(): not counted
        skip_callee, skip_caller = args.skip_call.split("@", 1) if args.skip_call else (None, None)
        skipping = False
        with open(log, errors="replace") as f:
            block = None
            for line in f:
                if line.startswith("IN:"):
                    block = []
                    continue
                m = INSN_RE.match(line)
                if m and block is not None:
                    block.append(int(m.group(1), 16))
                    continue
                if block is not None and (line.strip() == "" or line.startswith("Trace")):
                    if block:
                        blocks[block[0]] = tuple(block)
                    block = None
                m = TRACE_RE.match(line)
                if not m:
                    continue
                pc = int(m.group(1), 16)
                func = m.group(2).strip()
                if func == "profile_pause":
                    paused = True
                    continue
                if func == "profile_resume":
                    paused = False
                    continue
                if func == "profile_mark":
                    marks += 1
                    index = marks - 1
                    current = index // 2 if index % 2 == 0 and index // 2 < len(phases) else None
                    continue
                if skip_callee is not None:
                    if not skipping and func == skip_callee:
                        skipping = True
                    elif skipping and func == skip_caller:
                        skipping = False
                    if skipping:
                        continue
                if current is not None and not paused:
                    per_phase[current][blocks.get(pc, ())] += 1
        if marks < 2 * len(phases):
            print(f"profile.py: found {marks} phase marks, expected {2 * len(phases)}", file=sys.stderr)
            return 1
        # Every executed address -> (symbol, innermost inlined function, source line), from the ELF's DWARF.
        addresses = sorted({a for counter in per_phase for block in counter for a in block})
        where = locate(args.addr2line, args.elf, addresses)
        for name, counter, n in zip(phases, per_phase, counts):
            by_addr = collections.Counter()
            for block, executions in counter.items():
                for a in block:
                    by_addr[a] += executions
            total = sum(by_addr.values())
            print(f"== {name}: {total / n:.0f} instructions per evaluation ({n} evaluations)")
            for title, key in (("by function (symbol; inlined code counted in its caller)", 0),
                               ("by innermost function (inlined code counted where it was written)", 1),
                               ("by source line", 2)):
                agg = collections.Counter()
                for a, c in by_addr.items():
                    agg[where[a][key]] += c
                print(f"  -- {title}:")
                for k, c in agg.most_common(args.top):
                    print(f"  {c / n:9.1f}  {100.0 * c / total:5.1f} %  {k}")
                rest = sum(c for _, c in agg.most_common()[args.top:])
                if rest:
                    print(f"  {rest / n:9.1f}  {100.0 * rest / total:5.1f} %  (others)")
    finally:
        if args.keep_log:
            os.replace(log, args.keep_log)
        elif os.path.exists(log):
            os.remove(log)
    return 0


if __name__ == "__main__":
    sys.exit(main())
