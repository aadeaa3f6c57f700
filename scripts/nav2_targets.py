#!/usr/bin/python3
"""Checks the navigation targets of docs/planners.md on committed references.

    scripts/nav2_targets.py FOLDER[:BEFORE] ...

FOLDER is a results/reference folder run with the chosen navigation defaults, holding the agents
oracle, oracle-dwa and the learned agents; BEFORE (optional) is the folder of the same agents
with the settings before (agents named as in FOLDER, or NAME-before inside FOLDER itself). For
each folder it prints, per target, the measured value, the limit and met / missed. Standard
library only.
"""
import csv
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LEARNED = ["unet60", "unet60ext", "unet100", "unet100ext", "wide60ext-gt19-e2"]


def episodes(folder):
    with open(os.path.join(ROOT, "results", "reference", folder, "episodes.csv"), newline="") as f:
        return list(csv.DictReader(f))


def by_agent(rows):
    out = {}
    for r in rows:
        out.setdefault(r["agent"], []).append(r)
    return out


def mean(rs, col):
    return sum(float(r[col]) for r in rs) / len(rs)


def line(what, value, limit, ok):
    print(f"  {what}: {value} (target {limit}): {'met' if ok else 'missed'}")


def main():
    for spec in sys.argv[1:]:
        folder, _, before = spec.partition(":")
        a = by_agent(episodes(folder))
        b = by_agent(episodes(before)) if before else {}
        print(f"{folder}:")
        o, d = a["oracle"], a["oracle-dwa"]
        line("oracle recoveries / episode", f"{mean(o, 'recoveries'):.2f}", "<= 0.5",
             mean(o, "recoveries") <= 0.5)
        line("oracle jerk RMS / DWA's", f"{mean(o, 'jerk_rms') / mean(d, 'jerk_rms'):.2f}",
             "<= 1.1", mean(o, "jerk_rms") <= 1.1 * mean(d, "jerk_rms"))
        line("oracle duration / DWA's", f"{mean(o, 'duration_s'):.1f} / {mean(d, 'duration_s'):.1f} s",
             "<=", mean(o, "duration_s") <= mean(d, "duration_s"))
        line("oracle SPL vs DWA's", f"{mean(o, 'spl'):.3f} / {mean(d, 'spl'):.3f}", ">=",
             mean(o, "spl") >= mean(d, "spl"))
        learned = [x for x in LEARNED if x in a]
        best = max(learned, key=lambda x: mean(a[x], "spl"))
        r = a[best]
        n = len(r)
        print(f"  best learned agent (highest SPL): {best}")
        line("its success vs oracle's", f"{sum(int(x['success']) for x in r)} / "
             f"{sum(int(x['success']) for x in o)}", ">=",
             sum(int(x["success"]) for x in r) >= sum(int(x["success"]) for x in o))
        under = sum(float(x["under_object_s"]) > 0 for x in r)
        line("its episodes under objects", f"{under} of {n} ({100 * under / n:.1f} %)", "<= 5 %",
             under <= 0.05 * n)
        line("its SPL / oracle's", f"{mean(r, 'spl') / mean(o, 'spl'):.3f}", ">= 0.95",
             mean(r, "spl") >= 0.95 * mean(o, "spl"))
        fb = sum(int(x["fallback_plans"]) > 0 for x in r)
        line("its episodes with a fallback plan", f"{fb} of {n} ({100 * fb / n:.1f} %)", "<= 5 %",
             fb <= 0.05 * n)
        line("its collisions", str(sum(int(x["collisions"]) for x in r)), "0",
             sum(int(x["collisions"]) for x in r) == 0)
        worst = max(int(x["recoveries"]) for rs in a.values() for x in rs)
        line("most recoveries of one episode, every agent", str(worst), "<= 20", worst <= 20)
        for m in LEARNED[:4]:
            if m not in a:
                continue
            old = b.get(m) or a.get(m + "-before")
            if old:
                print(f"  {m} SPL before -> after: {mean(old, 'spl'):.3f} -> {mean(a[m], 'spl'):.3f}")


if __name__ == "__main__":
    main()
