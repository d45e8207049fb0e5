#!/usr/bin/env python3
"""Per-sequence success AUC of a seed group, seed by seed, from an sht_bench results.csv.

  scripts/seed_table.py OUT/benchmark/results.csv SHT,SHT-seed2,SHT-seed3 [OTHER,...]

Prints a Markdown table: one row per sequence (in the CSV's order) with the AUC of every entry
of the first list, their mean and range, then each entry of the second list (e.g. CSRT);
then the groups' ALL rows the same way.
"""
import csv
import statistics
import sys


def main():
    path, seeds = sys.argv[1], sys.argv[2].split(",")
    others = sys.argv[3].split(",") if len(sys.argv) > 3 else []
    auc, order, groups = {}, [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (row["group"], row["sequence"])
            if key not in auc:
                auc[key] = {}
                (groups if row["sequence"] == "ALL" else order).append(key)
            auc[key][row["tracker"]] = float(row["auc"])
    head = ["group", "sequence"] + seeds + ["mean", "range"] + others
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for key in order + groups:
        v = [auc[key][e] for e in seeds]
        cells = list(key) + ["%.3f" % x for x in v] + [
            "**%.3f**" % statistics.mean(v), "%.3f" % (max(v) - min(v))] + [
            "%.3f" % auc[key][e] for e in others]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
