"""Measure a command as README's timings are measured: wall time, the peak memory of its whole
process tree (the sum of the resident set sizes of the command and every process it started,
sampled every second) and the disk used by the folders it wrote.

    .venv/bin/python tools/measure.py --disk runs/reproduce -- make reproduce

Prints one line: wall minutes, peak memory (GiB), disk (MiB per folder), the machine's cores and
its load average before and after, so that a figure is quoted with the load it was taken at.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import psutil


def tree_rss(root: psutil.Process) -> int:
    """The resident set size (bytes) of ``root`` and all its descendants now."""
    total = 0
    for proc in [root, *root.children(recursive=True)]:
        try:
            total += proc.memory_info().rss
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return total


def folder_bytes(folder: Path) -> int:
    """The bytes of every file under ``folder`` (links not followed)."""
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file() and not p.is_symlink())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--disk", type=Path, action="append", default=[], help="folder to size")
    parser.add_argument("--interval", type=float, default=1.0, help="sampling interval (s)")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- the command")
    args = parser.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no command given (after --)")
    load_before = os.getloadavg()[0]
    start = time.monotonic()
    child = subprocess.Popen(command)
    proc, peak = psutil.Process(child.pid), 0
    while child.poll() is None:
        peak = max(peak, tree_rss(proc))
        time.sleep(args.interval)
    wall = time.monotonic() - start
    disk = ", ".join(f"{d} {folder_bytes(d) / 2**20:.0f} MiB" for d in args.disk if d.is_dir())
    print(
        f"measure: {' '.join(command)}: exit {child.returncode}, {wall / 60:.1f} min wall, "
        f"peak memory {peak / 2**30:.2f} GiB (process tree), disk {disk or '-'}; "
        f"{os.cpu_count()} cores, load average {load_before:.2f} before, "
        f"{os.getloadavg()[0]:.2f} after",
        file=sys.stderr,
    )
    return child.returncode


if __name__ == "__main__":
    sys.exit(main())
