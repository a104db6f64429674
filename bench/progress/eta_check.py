#!/usr/bin/env python3
"""How true a stage's progress ETAs are (issue 14): runs one stage command with its stderr on a
pseudo-terminal, so the live progress line is redrawn every half second, and compares each
line's ETA with the time the stage really took from that line on.

    bench/progress/eta_check.py [--min-left S] -- gt-compact -i packing.h5 -o out.h5 ...
    bench/progress/eta_check.py [--min-left S] --log runs/x/compact/stage.log

The second form reads a finished stage's log (gt-run writes one per stage, each line stamped
with the wall-clock time) and takes the last line's stamp as the end: a long run checked after
the fact, with no second run. A log that spans a resume is read from its last start.

Prints one row per ETA-carrying line (elapsed, ETA, real time left, ratio ETA / real), then a
summary line: how many lines gave an ETA, how many gave none, and the ratio's range over the
lines with at least --min-left seconds really left (default 5 s: below that the one-second
rounding of the line dominates). Exit 0 when every counted ratio is within a factor of two.
"""
import argparse
import datetime
import os
import pty
import re
import subprocess
import sys
import time

LINE = re.compile(r"elapsed (\d+) s, (?:ETA (\d+) s|(no ETA[^\r\n]*))")


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--min-left", type=float, default=5.0)
    parser.add_argument("--log", help="a finished stage's log (timestamped lines) instead of a command")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    if args.log:
        return from_log(args.log, args.min_left)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no stage command given")
    master, slave = pty.openpty()
    start = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    text = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        text += chunk
    code = process.wait()
    total = time.monotonic() - start
    lines = re.split(r"[\r\n]", text.decode(errors="replace"))
    return report(lines, total, code, args.min_left)


STAMP = re.compile(r"^(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(?:\.\d+)?) ")


def from_log(path: str, min_left: float) -> int:
    with open(path, errors="replace") as f:
        lines = [line.rstrip("\n") for line in f]
    stamped = [(datetime.datetime.fromisoformat(m.group(1)), line) for line in lines if (m := STAMP.match(line))]
    if not stamped:
        print(f"{path}: no timestamped lines")
        return 1
    # From the last start (elapsed restarts at 0 there) to the last line.
    start = 0
    previous = None
    for k, (_, line) in enumerate(stamped):
        m = LINE.search(line)
        if m:
            if previous is not None and float(m.group(1)) < previous:
                start = k
            previous = float(m.group(1))
    stamped = stamped[start:]
    first = next((t - datetime.timedelta(seconds=float(LINE.search(l).group(1))) for t, l in stamped if LINE.search(l)), None)
    if first is None:
        print(f"{path}: no progress lines")
        return 1
    total = (stamped[-1][0] - first).total_seconds()
    return report([line for _, line in stamped], total, 0, min_left)


def report(lines, total: float, code: int, min_left: float) -> int:
    seen, rows, none = set(), [], 0
    for line in lines:
        m = LINE.search(line)
        if not m or line in seen:
            continue
        seen.add(line)
        elapsed = float(m.group(1))
        if m.group(2) is None:
            none += 1
            continue
        eta, left = float(m.group(2)), total - elapsed
        rows.append((elapsed, eta, left))
    counted = [(e, eta, left) for e, eta, left in rows if left >= min_left]
    for elapsed, eta, left in rows:
        mark = "" if left >= min_left else "  (not counted)"
        ratio = eta / left if left > 0 else float("inf")
        print(f"elapsed {elapsed:6.0f} s  ETA {eta:6.0f} s  real {left:7.1f} s  ratio {ratio:6.2f}{mark}")
    ratios = [eta / left for _, eta, left in counted]
    if ratios:
        within = sum(1 for r in ratios if 0.5 <= r <= 2.0)
        print(f"stage exit {code}, {total:.0f} s; {len(rows)} lines with an ETA, {none} without; over the "
              f"{len(ratios)} with >= {min_left:g} s left: ratio {min(ratios):.2f} to {max(ratios):.2f}, "
              f"{within} within a factor of two")
    else:
        print(f"stage exit {code}, {total:.0f} s; {len(rows)} lines with an ETA, {none} without; none counted")
    return 0 if code == 0 and ratios and all(0.5 <= r <= 2.0 for r in ratios) else 1


if __name__ == "__main__":
    sys.exit(main())
