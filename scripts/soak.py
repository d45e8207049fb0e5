#!/usr/bin/python3
"""Soak test judge (docs/RELIABILITY.md): runs sht_soak, reads its resident-memory samples and
passes when the RSS at the end is within --max-growth percent of the RSS after warm-up.

    soak.py --binary build/devel/lib/sht_tracker/sht_soak --sequence test/data/sequences/Bird2 \
            --frames 20000 --warmup 2000 --out out/soak

Writes OUT/samples.csv (frame, rss_kb, hwm_kb, ms_per_frame) and OUT/report.txt, prints the
report and exits 0 on pass, 1 on fail (growth, rejected frames or a crash).
"""
import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

SAMPLE = re.compile(r"^sample frame=(\d+) rss_kb=(-?\d+) hwm_kb=(-?\d+) ms_per_frame=([\d.eE+-]+)")
DONE = re.compile(r"^done (.*)$")


def slope_kb_per_1000(points):
    """Least-squares slope of RSS over frames (kB per 1000 frames)."""
    n = len(points)
    if n < 2:
        return 0.0
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in points)
    return 1000.0 * sxy / sxx if sxx else 0.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--sequence", required=True)
    ap.add_argument("--frames", type=int, default=20000)
    ap.add_argument("--warmup", type=int, default=2000, help="frames before the reference sample")
    ap.add_argument("--sample-every", type=int, default=100)
    ap.add_argument("--max-growth", type=float, default=2.0, help="percent")
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--set", action="append", default=[], help="name=value for the tracker")
    args = ap.parse_args()
    if args.warmup >= args.frames:
        print(f"soak: --warmup {args.warmup} must be below --frames {args.frames}")
        return 2

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cmd = [args.binary, "--sequence", args.sequence, "--frames", str(args.frames),
           "--sample-every", str(args.sample_every)]
    for s in args.set:
        cmd += ["--set", s]
    started = time.time()
    samples, done_line, start_line = [], "", ""
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as proc:
        for line in proc.stdout:
            line = line.strip()
            m = SAMPLE.match(line)
            if m:
                samples.append((int(m[1]), int(m[2]), int(m[3]), float(m[4])))
                if len(samples) % 20 == 0:
                    print(f"soak: frame {m[1]} rss {m[2]} kB, {float(m[4]):.1f} ms/frame", flush=True)
            elif line.startswith("start "):
                start_line = line
            elif DONE.match(line):
                done_line = line
        stderr = proc.stderr.read()
        rc = proc.wait()
    wall = time.time() - started

    with open(out / "samples.csv", "w") as f:
        f.write("frame,rss_kb,hwm_kb,ms_per_frame\n")
        for s in samples:
            f.write(f"{s[0]},{s[1]},{s[2]},{s[3]:.3f}\n")

    problems = []
    if rc != 0:
        problems.append(f"sht_soak exited with status {rc}: {stderr.strip()[-500:]}")
    after = [s for s in samples if s[0] >= args.warmup]
    if not after or samples[-1][0] != args.frames:
        problems.append(f"no complete run: last sample at frame {samples[-1][0] if samples else 0}"
                        f" of {args.frames}")
        warm = end = peak = None
        growth = float("nan")
    else:
        warm, end = after[0], after[-1]
        peak = max(s[1] for s in after)
        growth = 100.0 * (end[1] - warm[1]) / warm[1]
        if growth >= args.max_growth:
            problems.append(f"RSS grew {growth:.2f} % from frame {warm[0]} to {end[0]}, limit "
                            f"{args.max_growth} %")

    lines = [
        f"command: {' '.join(cmd)}",
        start_line,
        done_line,
        f"wall clock: {wall:.0f} s",
    ]
    if warm:
        mean_ms = sum(s[3] for s in after) / len(after)
        lines += [
            f"RSS at start (frames loaded, before the tracker): {start_line.split('rss_kb=')[-1]} kB",
            f"RSS after warm-up (frame {warm[0]}): {warm[1]} kB",
            f"RSS at the end (frame {end[0]}): {end[1]} kB",
            f"RSS peak after warm-up: {peak} kB; high-water mark (VmHWM) at the end: {end[2]} kB",
            f"growth warm-up -> end: {growth:+.2f} % (limit {args.max_growth} %)",
            f"least-squares trend after warm-up: {slope_kb_per_1000([(s[0], s[1]) for s in after]):+.1f}"
            f" kB per 1000 frames",
            f"mean time after warm-up: {mean_ms:.1f} ms/frame",
        ]
    lines.append("result: " + ("PASS" if not problems else "FAIL: " + "; ".join(problems)))
    report = "\n".join(lines) + "\n"
    (out / "report.txt").write_text(report)
    print(report, end="")
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
