#!/usr/bin/python3
"""The ledger of judgements: every run of an agent on a judging set, from git history.

    scripts/judgements.py            writes results/judgements.csv and docs/judgements.md
    scripts/judgements.py --check    exits 1 when either differs from what history gives

A judging set is a map set that only judges: the test maps (maps/test), maps/heldout,
maps/heldout2 and maps/heldout3. For every committed version of every results/reference/*/
episodes.csv whose maps lie in a judging set, each agent whose rows differ from the previous
version of that file is one judgement: the commit that recorded it, its date, the reference
folder, the agent, its episodes and the code revision its run.yaml names. Standard library and
git only.
"""
import csv
import io
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SETS = [("maps/heldout3/", "heldout3"), ("maps/heldout2/", "heldout2"), ("maps/heldout/", "heldout"),
        ("maps/test/", "test")]


def git(*args):
    return subprocess.run(["git", "-C", ROOT, *args], check=True, capture_output=True,
                          text=True).stdout


def show(commit, path):
    try:
        return git("show", f"{commit}:{path}")
    except subprocess.CalledProcessError:
        return None


def judging_set(run_yaml):
    for prefix, name in SETS:
        if f"file: {prefix}" in run_yaml or f"file: ../{prefix}" in run_yaml:
            return name
    return None


def revision(run_yaml):
    for line in run_yaml.splitlines():
        if line.startswith("revision:"):
            return line.split(":", 1)[1].strip()
    return ""


def ledger():
    rows = []
    log = git("log", "--reverse", "--format=%H %cs", "--", "results/reference")
    previous = {}
    for line in log.splitlines():
        commit, date = line.split()
        changed = git("diff-tree", "--no-commit-id", "--name-only", "-r", commit,
                      "--", "results/reference").split()
        for folder in sorted({p.split("/")[2] for p in changed if p.endswith("/episodes.csv")}):
            path = f"results/reference/{folder}/episodes.csv"
            text = show(commit, path)
            run_yaml = show(commit, f"results/reference/{folder}/run.yaml") or ""
            if text is None:
                previous.pop(folder, None)
                continue
            which = judging_set(run_yaml)
            by = {}
            for r in csv.DictReader(io.StringIO(text)):
                key = {k: v for k, v in r.items() if not k.startswith("cycle_ms") and
                       k != "imagination_ms_mean"}  # wall-clock columns
                by.setdefault(r["agent"], []).append(tuple(sorted(key.items())))
            before = previous.get(folder, {})
            previous[folder] = by
            if which is None:
                continue
            for agent in sorted(by):
                if before.get(agent) == by[agent]:
                    continue
                rows.append({"set": which, "date": date, "commit": commit[:12], "reference": folder,
                             "agent": agent, "episodes": len(by[agent]),
                             "revision": revision(run_yaml)})
    return rows


def render(rows):
    out = io.StringIO()
    w = csv.DictWriter(out, ["set", "date", "commit", "reference", "agent", "episodes", "revision"],
                       lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    md = ["# The ledger of judgements", "",
          "Every run of an agent on a judging set (the test maps, maps/heldout, maps/heldout2,",
          "maps/heldout3) that a committed reference recorded, from git history",
          "(`scripts/judgements.py`; results/judgements.csv holds the same rows). A judgement is an",
          "agent whose episodes in a reference differ from that file's previous version. An",
          "experiment that ran again with the same results is not a new row.", "",
          "| judging set | agents judged | agent configurations (distinct names) |", "|---|---|---|"]
    for _, name in reversed(SETS):
        sel = [r for r in rows if r["set"] == name]
        md.append(f"| {name} | {len(sel)} | {len({r['agent'] for r in sel})} |")
    md += ["", "| set | date | commit | reference | agent | episodes | revision |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| " + " | ".join(str(r[k]) for k in
                                    ["set", "date", "commit", "reference", "agent", "episodes",
                                     "revision"]) + " |")
    return out.getvalue(), "\n".join(md) + "\n"


def main():
    csv_text, md_text = render(ledger())
    targets = {os.path.join(ROOT, "results", "judgements.csv"): csv_text,
               os.path.join(ROOT, "docs", "judgements.md"): md_text}
    if "--check" in sys.argv[1:]:
        for path, text in targets.items():
            if not os.path.exists(path) or open(path).read() != text:
                sys.exit(f"judgements: {os.path.relpath(path, ROOT)} is stale: run scripts/judgements.py")
        return
    for path, text in targets.items():
        with open(path, "w") as f:
            f.write(text)
        print(f"judgements: wrote {os.path.relpath(path, ROOT)}")


if __name__ == "__main__":
    main()
