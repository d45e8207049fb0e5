#!/usr/bin/env python3
"""Chooses the status thresholds on dev + val: runs sht_track --log on every sequence with every
seed, then, over a grid of the reported status's thresholds (with the translation filter: the
L2-RLS confidence below which the status is lost, lost_threshold, and the filter's own PSR below
which it is low confidence, status_low_psr), prints the false-tracking and missed shares pooled
over all frames, and the pair whose larger share, each relative to its limit (--max-false,
--max-missed), is the smallest: the pair with the widest margin on both.

The reported status does not feed back into the search (tracker.cpp: the search uses the
confidence alone), so the logs of one run serve every status_low_psr; lost_threshold also steers
the search, so its rows other than the run's own are indicative only and a chosen value is
re-measured by the benchmark.

  scripts/calibrate_status.py --params config/default.yaml --seeds 1,2,3 --out out/calibrate
"""
import concurrent.futures
import csv
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(HERE, "scripts"))
from sweep import DEV, built, set_parser, val_sequences  # noqa: E402  (the same sets and options)


def run(track, seq_dir, gt, params, seed, log):
    cmd = [track, "--sequence", seq_dir, "--output", log + ".txt", "--log", log, "--quiet",
           "--params", params, "--set", "seed=%d" % seed]
    if gt:
        cmd += ["--groundtruth", gt]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = []
    with open(log) as f:
        for i, r in enumerate(csv.DictReader(f)):
            if i == 0 or r["iou"] == "":
                continue  # the init frame is not scored
            rows.append((float(r["confidence"]), float(r["filter_psr"]), float(r["iou"]),
                         r["status"]))
    return rows


def shares(rows, conf_low, psr_low):
    tracking = [(c >= conf_low and p >= psr_low, iou) for c, p, iou, _ in rows]
    reported = [iou for t, iou in tracking if t]
    good = [t for t, iou in tracking if iou >= 0.5]
    false = sum(1 for iou in reported if iou < 0.1) / max(1, len(reported))
    missed = sum(1 for t in good if not t) / max(1, len(good))
    return false, missed, len(reported)


def main():
    ap = set_parser(__doc__, "calibrate")
    ap.add_argument("--params", default=os.path.join(HERE, "config", "default.yaml"))
    ap.add_argument("--track", default=built("sht_track"))
    ap.add_argument("--max-false", type=float, default=0.05)
    ap.add_argument("--max-missed", type=float, default=0.15)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    jobs = []
    for group, root, names in (("dev", a.dev, DEV), ("val", a.val, val_sequences(a.val))):
        for name in names:
            base, _, target = name.partition(":")
            gt = os.path.join(root, base, "groundtruth_rect.%s.txt" % target) if target else ""
            for seed in (int(s) for s in a.seeds.split(",")):
                log = os.path.join(a.out, "%s_%s_s%d.csv" % (group, name.replace(":", "-"), seed))
                jobs.append((group, (a.track, os.path.join(root, base), gt, a.params, seed, log)))
    rows = {"dev": [], "val": []}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = [(g, pool.submit(run, *args)) for g, args in jobs]
        for g, fut in futures:
            rows[g] += fut.result()
    every = rows["dev"] + rows["val"]
    as_now = {g: [(1.0 if s == "tracking" else 0.0, 0.0, iou, s) for _, _, iou, s in r]
              for g, r in (("dev", rows["dev"]), ("val", rows["val"]), ("all", every))}
    print("reported as now (status column): " + ", ".join(
        "%s false %.3f missed %.3f" % (g, *shares(as_now[g], 0.5, 0.0)[:2])
        for g in ("dev", "val", "all")))
    print("%8s %8s %18s %18s %18s" % ("lost", "psr", "dev false/missed", "val false/missed",
                                      "all false/missed"))
    best = None
    for conf in (0.0, 0.10, 0.15, 0.20, 0.25, 0.35):
        for psr in (5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0):
            cols = [shares(rows[g], conf, psr) for g in ("dev", "val")] + [shares(every, conf, psr)]
            print("%8.2f %8.1f %s" % (conf, psr, " ".join("%8.3f/%-9.3f" % c[:2] for c in cols)))
            f_all, m_all, _ = cols[2]
            worst = max(f_all / a.max_false, m_all / a.max_missed)
            if best is None or worst < best[0]:
                best = (worst, conf, psr, m_all, f_all)
    print("chosen: lost_threshold %.2f, status_low_psr %.1f: missed %.3f, false tracking %.3f "
          "(all; the larger is %.2f of its limit)" % (best[1:] + (best[0],)))

if __name__ == "__main__":
    sys.exit(main())
