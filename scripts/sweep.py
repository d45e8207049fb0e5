#!/usr/bin/env python3
"""Measures parameter variants on the dev and val sets over several seeds with sht_bench.

Every variant is a set of NAME=VALUE overrides of config/default.yaml (or of --base FILE); each
runs with every seed in --seeds. Prints, per variant, the success AUC averaged over the seeds
for dev, val and drone apart (and their seed-by-seed values; drone is val's drone video, which
stays in val), then a per-sequence table; writes the raw figures to OUT/sweep.csv. This is how defaults are decided (docs/ACCURACY.md): on dev and
val together, never one sequence.

  scripts/sweep.py --out out/sweep --seeds 1,2,3 \\
      base: tf=use_translation_filter=true tf2=use_translation_filter=true,translation_filter_weight=2
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEV = ["Bird2", "Boy", "Dog", "DragonBaby", "Girl", "Jogging:1", "MountainBike"]
# val's drone video (UAV123, DTB70): a group of its own as well as in val.
DRONE = ["UAV-building5", "UAV-car16_1", "UAV-person12_1", "DTB-MountainBike6", "DTB-Surfing06"]


def val_sequences(folder):
    """Every sequence folder (one with img/) of the val set, in name order."""
    return sorted(d for d in os.listdir(folder) if os.path.isdir(os.path.join(folder, d, "img")))


def seq_name(arg):
    base, _, target = arg.partition(":")
    return base + ("-" + target if target else "")


def built(tool):
    """The path of a program of the default build (build/devel/lib/sht_tracker)."""
    return os.path.join(HERE, "build", "devel", "lib", "sht_tracker", tool)


def set_parser(doc, out):
    """The options calibrate_status.py shares: --out (default out/OUT), --seeds, --dev, --val."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--out", default=os.path.join(HERE, "out", out))
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--dev", default=os.path.join(HERE, "..", "shared", "datasets", "otb"))
    ap.add_argument("--val", default=os.path.join(HERE, "..", "shared", "datasets", "val"))
    return ap


def main():
    ap = set_parser(__doc__, "sweep")
    ap.add_argument("--base", default=os.path.join(HERE, "config", "default.yaml"))
    ap.add_argument("--bench", default=built("sht_bench"))
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--groups", default="dev,val,drone",
                    help="of dev, val, drone (drone alone runs only val's drone sequences)")
    ap.add_argument("--csrt", action="store_true", help="also run OpenCV's CSRT once")
    ap.add_argument("variants", nargs="+",
                    help="NAME=OVERRIDES, OVERRIDES a comma-separated list of param=value "
                         "('NAME:' for the base alone)")
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    os.makedirs(a.out, exist_ok=True)
    groups = a.groups.split(",")
    val = val_sequences(a.val) if "val" in groups or "drone" in groups else []
    seqs = []
    if "dev" in groups:
        seqs += [os.path.join(a.dev, s) for s in DEV]
    if "val" in groups:
        seqs += [os.path.join(a.val, s) for s in val]
    elif "drone" in groups:
        seqs += [os.path.join(a.val, s) for s in val if s in DRONE]
    group_of = {seq_name(s): "dev" for s in DEV}
    group_of.update({seq_name(s): "val" for s in val})

    def in_group(s, g):
        return g == "all" or group_of[s] == g or (g == "drone" and s in DRONE)

    base = open(a.base).read()
    params = []
    names = []
    for v in a.variants:
        name, sep, overrides = v.partition("=") if "=" in v.split(":")[0] else v.partition(":")
        names.append(name)
        pairs = [o.split("=", 1) for o in overrides.split(",") if o]
        for seed in seeds:
            path = os.path.join(a.out, "%s_s%d.yaml" % (name, seed))
            with open(path, "w") as f:
                f.write(base + "\n")
                for k, val in pairs:
                    f.write("%s: %s\n" % (k, val))
                f.write("seed: %d\n" % seed)
            params += ["--params", "%s_s%d=%s" % (name, seed, path)]
    cmd = [a.bench, "--output", os.path.join(a.out, "bench"), "--trackers",
           "CSRT" if a.csrt else "none", "--jobs", a.jobs, "--quiet"] + params + seqs
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)

    auc = {}  # (entry, sequence) -> auc
    cpu = {}
    status = {}  # entry -> (false tracking, missed, CPU ms per frame) pooled over every frame
    with open(os.path.join(a.out, "bench", "benchmark", "results.csv")) as f:
        for row in csv.DictReader(f):
            auc[(row["tracker"], row["sequence"])] = float(row["auc"])
            cpu[(row["tracker"], row["sequence"])] = float(row["cpu_ms_per_frame"])
            if row["sequence"] == "ALL" and row["group"] == "all":
                status[row["tracker"]] = tuple(
                    float(row[k]) if row[k] != "n/a" else float("nan")
                    for k in ("false_tracking", "missed", "cpu_ms_per_frame"))
    seq_names = [seq_name(os.path.basename(s)) for s in seqs]
    with open(os.path.join(a.out, "sweep.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["variant", "seed", "sequence", "group", "drone", "auc", "cpu_ms"])
        for name in names:
            for seed in seeds:
                for s in seq_names:
                    e = "%s_s%d" % (name, seed)
                    w.writerow([name, seed, s, group_of[s], int(s in DRONE), auc[(e, s)],
                                cpu[(e, s)]])
    print("%-14s %s" % ("variant", "  ".join("%-28s" % g for g in groups + ["all"])))
    for name in names:
        cols = []
        for g in groups + ["all"]:
            members = [s for s in seq_names if in_group(s, g)]
            per_seed = [statistics.mean(auc[("%s_s%d" % (name, sd), s)] for s in members)
                        for sd in seeds]
            cols.append("%.3f (%s)" % (statistics.mean(per_seed),
                                       " ".join("%.3f" % x for x in per_seed)))
        print("%-14s %s" % (name, "  ".join("%-28s" % c for c in cols)))
    if a.csrt:
        for g in groups + ["all"]:
            members = [s for s in seq_names if in_group(s, g)]
            print("CSRT %s %.3f" % (g, statistics.mean(auc[("CSRT", s)] for s in members)))
    print("\nover every sequence run, per seed: false tracking / missed (pooled over the frames)"
          + (", CPU time per frame / CSRT's" if a.csrt else ""))
    for name in names:
        cells = []
        for sd in seeds:
            ft, missed, ms = status["%s_s%d" % (name, sd)]
            cells.append("%.3f/%.3f" % (ft, missed) +
                         (" %.2fx" % (ms / status["CSRT"][2]) if a.csrt else ""))
        print("%-14s %s" % (name, "  ".join(cells)))
    print("\nper sequence (AUC, mean over seeds):")
    print("%-18s" % "sequence" + "".join("%10s" % n[:10] for n in names) +
          ("      CSRT" if a.csrt else ""))
    for s in seq_names:
        line = "%-18s" % s
        for name in names:
            line += "%10.3f" % statistics.mean(auc[("%s_s%d" % (name, sd), s)] for sd in seeds)
        if a.csrt:
            line += "%10.3f" % auc[("CSRT", s)]
        print(line)
    print("\nCPU ms/frame (mean over sequences and seeds): " + ", ".join(
        "%s %.2f" % (n, statistics.mean(cpu[("%s_s%d" % (n, sd), s)] for sd in seeds
                                         for s in seq_names)) for n in names))


if __name__ == "__main__":
    sys.exit(main())
