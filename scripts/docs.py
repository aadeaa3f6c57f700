#!/usr/bin/python3
"""Writes the result tables of README.md and docs/*.md from results/reference.

A table is the text between a marker line

    <!-- generated: KIND ARGS -->

and the next `<!-- end generated -->` line. KINDS:

    navigation DIRS TITLE     success, collisions, time under objects and SPL with their 95 %
                              intervals (stats.csv), length, fallback time and episodes, episodes
                              with time under objects, stuck / timeout (episodes.csv; wall-clock columns are left out:
                              they depend on what else ran, make bench measures speed)
                              of every agent of results/reference/DIR (DIRS: one folder, or
                              several joined by '+', their agents side by side; DIR:A,B,...
                              takes only the agents A, B, ... of DIR)
    detail DIRS TITLE         the paper's Table III (trajectory length, duration, average
                              velocity) and the rest of the key metrics (clearance, recoveries,
                              keep-outs, jerk, curvature), each with its 95 % interval
    run DIRS TITLE            how each reference was made (summary.md and run.yaml): the
                              revision, the machine, the arithmetic, the episodes run by the
                              last invocation and taken from an earlier one, and its wall time
    drive DIRS TITLE          how each agent drives: success, collisions, episodes with time under
                              objects, mean SPL, recoveries per episode (and the most of one
                              episode), jerk RMS, mean duration, episodes with a fallback plan
                              and stuck episodes (episodes.csv), an agent a row
    targets DIRS TITLE        the navigation targets of docs/planners.md, a column per folder of
                              DIRS (each with oracle, oracle-dwa and the chosen agent
                              wide60ext-gt19-e2): oracle's recoveries, jerk, duration and SPL
                              against DWA's; the chosen agent's success against oracle's,
                              episodes under objects, SPL against oracle's, fallback episodes
                              and collisions; the most recoveries of an episode of any agent
                              with the defaults (not NAME-before); each with met or missed; and
                              the paper's four models' SPL before -> after, from the agents
                              NAME-before of the folder or from a second folder (DIR/BEFORE)
    imagination DIRS TITLE    the paper's Table II (imagination, in-object and out-of-object
                              pixels), IoU against own truth, in-object share, IoU against the
                              normal truth, F1 and the post-processing of every column of
                              results/reference/DIR/table_imagination.csv
    options TOOL FLAG         what `TOOL FLAG` prints (the episode options' table of
                              docs/options.md, from imaginav-navigate --options-table); the
                              tool is looked for in --bin DIR (default build/bin); without it
                              the table is left as it is (the C++ tests check that one)

TITLE may contain spaces and runs to the end of the marker. `scripts/docs.py` rewrites the files;
`scripts/docs.py --check` exits 1 naming the first line that differs from what the files give
(the test suite runs it); `--root DIR` works on another copy of the repository. Standard library
only.
"""
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if "--root" in sys.argv[1:]:  # another copy of the repository (the test edits one)
    ROOT = os.path.abspath(sys.argv[sys.argv.index("--root") + 1])
BIN = os.path.join(ROOT, "build", "bin")
if "--bin" in sys.argv[1:]:
    BIN = os.path.abspath(sys.argv[sys.argv.index("--bin") + 1])
FILES = ["README.md", "docs/results.md", "docs/agents.md", "docs/options.md", "docs/planners.md"]
MARK = re.compile(r"^<!-- generated: (\w+) (\S+) (.*) -->$")
END = "<!-- end generated -->"


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def agents_in_order(episodes):
    seen = []
    for r in episodes:
        if r["agent"] not in seen:
            seen.append(r["agent"])
    return seen


def load(folders):
    # FOLDERS: one results/reference folder, or several joined by '+' (their agents side by side).
    episodes, stats, agents = [], {}, []
    for spec in folders.split("+"):
        folder, _, pick = spec.partition(":")
        base = os.path.join(ROOT, "results", "reference", folder)
        ep = rows(os.path.join(base, "episodes.csv"))
        episodes += ep
        for r in rows(os.path.join(base, "stats.csv")):
            if not r["vs"]:
                stats[(r["metric"], r["agent"])] = r
        # The experiment's order: the columns of table_navigation.csv that ran episodes.
        with open(os.path.join(base, "table_navigation.csv"), newline="") as f:
            header = next(csv.reader(f))[1:]
        ran = set(agents_in_order(ep))
        if pick:
            missing = [a for a in pick.split(",") if a not in ran]
            if missing:
                sys.exit(f"docs: results/reference/{folder} has no agent {missing[0]}")
            ran = set(pick.split(","))
        agents += [a for a in header if a in ran and a not in agents]
    return episodes, stats, agents


def with_ci(stats, a, metric, scale, digits, unit=""):
    s = stats[(metric, a)]
    f = lambda x: f"{float(x) * scale:.{digits}f}"
    return f"{f(s['mean'])}{unit} [{f(s['ci_low'])}, {f(s['ci_high'])}]"


def table(title, agents, lines):
    out = ["| " + title + " | " + " | ".join(agents) + " |",
           "|---|" + "---|" * len(agents)]
    for name, cell in lines:
        out.append("| " + name + " | " + " | ".join(cell(a) for a in agents) + " |")
    return out


def detail(folders, title):
    _, stats, agents = load(folders)
    ci = lambda metric, scale, digits, unit="": (
        lambda a: with_ci(stats, a, metric, scale, digits, unit))
    return table(title, agents, [
        ("trajectory length [m]", ci("path_length_m", 1, 2)),
        ("duration [s]", ci("duration_s", 1, 1)),
        ("average velocity [m/s]", ci("avg_velocity_mps", 1, 3)),
        ("min. clearance [m]", ci("min_clearance_m", 1, 3)),
        ("time with clearance < 0.1 m", ci("safety_share_0.1", 100, 1, " %")),
        ("recoveries", ci("recoveries", 1, 2)),
        ("keep-out zones", ci("keepouts", 1, 2)),
        ("jerk RMS [m/s^3]", ci("jerk_rms", 1, 2)),
        ("curvature [1/m]", ci("curvature_mean", 1, 2)),
    ])


def navigation(folders, title):
    episodes, stats, agents = load(folders)
    by = {a: [r for r in episodes if r["agent"] == a] for a in agents}

    def mean(a, col):
        v = [float(r[col]) for r in by[a]]
        return sum(v) / len(v)

    def ci(a, metric, scale, digits, unit=""):
        return with_ci(stats, a, metric, scale, digits, unit)

    lines = [
        ("success", lambda a: f"{100 * mean(a, 'success'):.1f} %"),
        ("collisions", lambda a: str(sum(int(r["collisions"]) for r in by[a]))),
        ("time under objects", lambda a: ci(a, "under_object_share", 100, 1, " %")),
        ("SPL", lambda a: ci(a, "spl", 1, 2)),
        ("length [m]", lambda a: f"{mean(a, 'path_length_m'):.2f}"),
        ("time on a fallback plan [s]", lambda a: f"{mean(a, 'fallback_s'):.1f}"),
        ("episodes with a fallback plan",
         lambda a: str(sum(int(r["fallback_plans"]) > 0 for r in by[a]))),
        ("episodes with time under objects",
         lambda a: str(sum(float(r["under_object_s"]) > 0 for r in by[a]))),
        ("stuck / timeout", lambda a: "%d / %d" % (sum(r["reason"] == "stuck" for r in by[a]),
                                                    sum(r["reason"] == "timeout" for r in by[a]))),
    ]
    return table(title, agents, lines)


def drive(folders, title):
    episodes, _, agents = load(folders)
    out = ["| " + title + " | success | collisions | episodes under objects | SPL | "
           "recoveries / episode (max) | jerk RMS [m/s^3] | duration [s] | fallback episodes | "
           "stuck |", "|---|---|---|---|---|---|---|---|---|---|"]
    for a in agents:
        rs = [r for r in episodes if r["agent"] == a]
        n = len(rs)
        mean = lambda col: sum(float(r[col]) for r in rs) / n
        out.append("| %s | %d / %d | %d | %d | %.3f | %.2f (%d) | %.2f | %.1f | %d | %d |" % (
            a, sum(int(r["success"]) for r in rs), n, sum(int(r["collisions"]) for r in rs),
            sum(float(r["under_object_s"]) > 0 for r in rs), mean("spl"), mean("recoveries"),
            max(int(r["recoveries"]) for r in rs), mean("jerk_rms"), mean("duration_s"),
            sum(int(r["fallback_plans"]) > 0 for r in rs), sum(r["reason"] == "stuck" for r in rs)))
    return out


PAPER_MODELS = ["unet60", "unet60ext", "unet100", "unet100ext"]
CHOSEN = "wide60ext-gt19-e2"


def targets(folders, title):
    cols = []
    for spec in folders.split("+"):
        folder, _, before = spec.partition("/")
        by, old = {}, {}
        for r in load(folder)[0]:
            if r["agent"].endswith("-before"):
                old.setdefault(r["agent"][:-len("-before")], []).append(r)
            else:
                by.setdefault(r["agent"], []).append(r)
        if before:
            for r in load(before)[0]:
                old.setdefault(r["agent"], []).append(r)
        mean = lambda rs, col: sum(float(r[col]) for r in rs) / len(rs)
        count = lambda rs, f: sum(1 for r in rs if f(r))
        wins = lambda rs: count(rs, lambda r: r["success"] == "1")
        mark = lambda ok: "met" if ok else "missed"
        o, d, b = by["oracle"], by["oracle-dwa"], by[CHOSEN]
        n = len(b)
        under = count(b, lambda r: float(r["under_object_s"]) > 0)
        fallback = count(b, lambda r: int(r["fallback_plans"]) > 0)
        worst = max(int(r["recoveries"]) for rs in by.values() for r in rs)
        models = ", ".join("%.3f -> %.3f" % (mean(old[m], "spl"), mean(by[m], "spl"))
                           for m in PAPER_MODELS if m in by and m in old) or "-"
        cols.append([
            "%.2f: %s" % (mean(o, "recoveries"), mark(mean(o, "recoveries") <= 0.5)),
            "%.2f: %s" % (mean(o, "jerk_rms") / mean(d, "jerk_rms"),
                          mark(mean(o, "jerk_rms") <= 1.1 * mean(d, "jerk_rms"))),
            "%.1f / %.1f s: %s" % (mean(o, "duration_s"), mean(d, "duration_s"),
                                   mark(mean(o, "duration_s") <= mean(d, "duration_s"))),
            "%.3f / %.3f: %s" % (mean(o, "spl"), mean(d, "spl"),
                                 mark(mean(o, "spl") >= mean(d, "spl"))),
            "%d / %d: %s" % (wins(b), wins(o), mark(wins(b) >= wins(o))),
            "%d of %d: %s" % (under, n, mark(under <= 0.05 * n)),
            "%.3f: %s" % (mean(b, "spl") / mean(o, "spl"),
                          mark(mean(b, "spl") >= 0.95 * mean(o, "spl"))),
            "%d of %d: %s" % (fallback, n, mark(fallback <= 0.05 * n)),
            "%d: %s" % (sum(int(r["collisions"]) for r in b),
                        mark(all(r["collisions"] == "0" for r in b))),
            "%d: %s" % (worst, mark(worst <= 20)),
            models,
        ])
    names = ["oracle: recoveries / episode (<= 0.5)", "oracle: jerk RMS / DWA's (<= 1.1)",
             "oracle: duration against DWA's (<=)", "oracle: SPL against DWA's (>=)",
             "chosen agent: successes against oracle's (>=)",
             "chosen agent: episodes under objects (<= 5 %)",
             "chosen agent: SPL / oracle's (>= 0.95)",
             "chosen agent: episodes with a fallback plan (<= 5 %)",
             "chosen agent: collisions (0)",
             "most recoveries of one episode, any agent (<= 20)",
             "SPL before -> after: " + ", ".join(PAPER_MODELS)]
    out = ["| " + title + " | " + " | ".join(s.partition("/")[0] for s in folders.split("+")) + " |",
           "|---|" + "---|" * len(cols)]
    for i, name in enumerate(names):
        out.append("| " + name + " | " + " | ".join(c[i] for c in cols) + " |")
    return out


def current_column(name):
    """An imagination column under today's name (imagination::CurrentImaginationColumn): tables
    written before it name the post-processings NAME:paper and NAME:none and the paper's figures
    NAME_paper (written only for the paper's own models)."""
    for old, new in ((":paper", "+postprocess_paper"), (":none", "+postprocess_none")):
        if name.endswith(old):
            return name[:-len(old)] + new
    if name.endswith("_paper"):
        return "paper:" + name[:-len("_paper")]
    return name


def imagination(folders, title):
    cols, get = [], {}
    for folder in folders.split("+"):
        path = os.path.join(ROOT, "results", "reference", folder, "table_imagination.csv")
        table = [{current_column(k): v for k, v in r.items()} for r in rows(path)]
        new = [c for c in table[0].keys() if c != "metric" and c not in cols]
        cols += new
        for r in table:
            get.setdefault(r["metric"], {}).update({c: r[c] for c in new})
    out = ["| " + title + " | " + " | ".join(cols) + " |", "|---|" + "---|" * len(cols)]
    def cell(metric, c, digits):
        v = get.get(metric, {}).get(c, "")
        return f"{float(v):.{digits}f}" if v else ""

    for metric, name, digits in [("imagination_pixels", "imagination pixels", 0),
                                 ("in_object_pixels", "in-object pixels", 0),
                                 ("out_of_object_pixels", "out-of-object pixels", 0),
                                 ("iou_own", "IoU against own truth", 3),
                                 ("in_object_share", "in-object share", 3),
                                 ("iou_normal", "IoU against the normal truth", 3),
                                 ("f1_own", "F1 against own truth", 3)]:
        if metric in get:
            out.append("| " + name + " | " + " | ".join(cell(metric, c, digits) for c in cols) +
                       " |")

    def post(c):  # the post-processing a column used: threshold / mask, or the dilate radius
        t, sigma, radius = (get.get(m, {}).get(c, "") for m in
                            ("threshold", "mask_sigma_px", "dilate_radius_px"))
        if radius and float(radius) > 0:
            return f"radius {float(radius):g} px"
        if radius and float(radius) == 0:
            return "the hits only"
        if not t or c.startswith("paper:"):
            return ""
        if c.endswith("+postprocess_paper"):  # 0.2 unless the column's options set another threshold
            return f"{float(t):g} / paper mask"
        return f"{float(t):g} / " + (f"{float(sigma):g} px" if sigma and float(sigma) > 0
                                      else "no mask")

    if "threshold" in get:
        out.append("| threshold / mask | " + " | ".join(post(c) for c in cols) + " |")
    return out


def run(folders, title):
    names, facts = folders.split("+"), []
    for folder in names:
        base = os.path.join(ROOT, "results", "reference", folder)
        with open(os.path.join(base, "summary.md")) as f:
            text = f.read()
        with open(os.path.join(base, "run.yaml")) as f:
            run_yaml = f.read()
        grab = lambda pattern, where=text: (re.search(pattern, where, re.M) or [None, ""])[1]
        facts.append({
            "revision": grab(r"^Git revision: (\S+)"),
            "machine": grab(r"^Machine: (.*?)\s*$"),
            "arithmetic": grab(r"^\s+precision: (\S+)", run_yaml),
            "episodes": grab(r"^Episodes: (\d+ \(.*?\))"),
            "wall time of that run [s]": grab(r"^Wall time of this run: ([\d.]+) s"),
        })
    out = ["| " + title + " | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for key in ["revision", "machine", "arithmetic", "episodes", "wall time of that run [s]"]:
        out.append("| " + key + " | " + " | ".join(f[key] for f in facts) + " |")
    return out


def options(tool, flag):
    exe = os.path.join(BIN, tool)
    if not os.access(exe, os.X_OK):
        return None
    out = subprocess.run([exe, flag.strip()], check=True, capture_output=True, text=True).stdout
    return out.rstrip("\n").split("\n")


KINDS = {"navigation": navigation, "drive": drive, "targets": targets, "detail": detail, "imagination": imagination, "run": run,
         "options": options}


def render(text, where):
    lines = text.split("\n")
    out, i = [], 0
    while i < len(lines):
        out.append(lines[i])
        m = MARK.match(lines[i])
        i += 1
        if not m:
            continue
        kind, folder, title = m.groups()
        if kind not in KINDS:
            sys.exit(f"docs: {where}: unknown table kind '{kind}'")
        j = i
        while j < len(lines) and lines[j] != END:
            j += 1
        if j == len(lines):
            sys.exit(f"docs: {where}: table '{kind} {folder}' has no '{END}' line")
        made = KINDS[kind](folder, title)
        out.extend(lines[i:j] if made is None else made)
        out.append(END)
        i = j + 1
    return "\n".join(out)


def main():
    check = "--check" in sys.argv[1:]
    for name in FILES:
        path = os.path.join(ROOT, name)
        if not os.path.exists(path):
            continue
        with open(path) as f:
            old = f.read()
        new = render(old, name)
        if new == old:
            continue
        if check:
            a, b = old.split("\n"), new.split("\n")
            k = next((k for k in range(min(len(a), len(b))) if a[k] != b[k]), min(len(a), len(b)))
            print(f"docs: {name} line {k + 1} differs from results/reference "
                  f"(run scripts/docs.py): {a[k] if k < len(a) else ''!r}", file=sys.stderr)
            sys.exit(1)
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write(new)
        os.replace(tmp, path)
        print(f"docs: rewrote the tables of {name}")


if __name__ == "__main__":
    main()
