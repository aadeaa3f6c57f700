"""Every declared option of imaginav-navigate at its limits, on a 3 s episode.

Usage: /usr/bin/python3 tests/tools/option_sweep.py BIN_DIR [--jobs N] [--only FLAG ...]

The options come from the one option table (`imaginav-navigate --options-table`). Each is run at
its minimum and its maximum (1e12 and 1e300 where the range is open above), just outside both,
NaN, +inf, -inf and '' (bools: true, false, 2 and ''; enums: each choice, a wrong one and '').
Every run must exit 0 (an episode) or 2 (one line of bad input), never by a signal, within its
time limit, with a peak resident set of at most 2 GiB (os.wait4's ru_maxrss). Prints one line
per failure and a summary; exit status 1 on any failure.
"""
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAX_RSS_KIB = 2 * 1024 * 1024
RUN_SECONDS = 300
BASE = ["--map", os.path.join(ROOT, "maps", "test", "scenario8.yaml"), "--path", "p1",
        "--agent", "dilate", "--timeout", "3"]


def options(binary):
    """(flag, kind, range text, choices) of every row of the option table."""
    table = subprocess.run([binary, "--options-table"], capture_output=True, text=True,
                           check=True).stdout
    rows = []
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 7 or not cells[1].startswith("`--"):
            continue
        rows.append((cells[1].strip("`"), cells[2], cells[4]))
    return rows


def number_text(v, integer):
    if integer and math.isfinite(v):
        return str(int(v))
    return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else
                                             ("inf" if v > 0 else "-inf"))


def values(kind, text):
    """The values to try for one option."""
    if kind == "bool":
        return ["true", "false", "2", ""]
    if kind == "enum":
        return [c.strip() for c in text.split(",")] + ["bogus", ""]
    if kind == "text":
        return ["", "x"]
    integer = kind == "integer"
    lo, hi, lo_open, hi_open = -math.inf, math.inf, False, False
    m = re.match(r"([\[(])([^,]+), ([^\])]+)([\])])", text)
    if m:
        lo, hi = float(m.group(2)), float(m.group(3))
        lo_open, hi_open = m.group(1) == "(", m.group(4) == ")"
    elif text.startswith(">="):
        lo = float(text[2:].split()[0])
    elif text.startswith(">"):
        lo, lo_open = float(text[1:].split()[0]), True
    out = []
    step = 1.0 if integer else None

    def near(v, up):
        return v + (1 if up else -1) * step if integer else math.nextafter(v, math.inf if up
                                                                           else -math.inf)
    if math.isfinite(lo):
        inside = near(lo, True) if lo_open else lo
        outside = lo if lo_open else near(lo, False)
        out += [inside, outside]
    if math.isfinite(hi):
        inside = near(hi, False) if hi_open else hi
        outside = hi if hi_open else near(hi, True)
        out += [inside, outside]
    else:
        out += [1e12, 1e300] if not integer else [2 ** 31 - 1, 2 ** 31]
    texts = [number_text(v, integer) for v in out]
    return texts + ["nan", "inf", "-inf", ""]


def measured(binary, flag, value, out):
    """Runs one case under a small helper that reports the child's exit and peak memory."""
    helper = ("import os,sys,resource\n"
              "pid=os.fork()\n"
              "if pid==0:\n"
              "  fd=os.open(os.devnull,os.O_WRONLY); os.dup2(fd,1)\n"
              "  os.execv(sys.argv[1],sys.argv[1:])\n"
              "_,status,ru=os.wait4(pid,0)\n"
              "sig=os.WTERMSIG(status) if os.WIFSIGNALED(status) else 0\n"
              "code=os.WEXITSTATUS(status) if os.WIFEXITED(status) else -1\n"
              "sys.stdout.write('%d %d %d\\n'%(sig,code,ru.ru_maxrss))\n")
    args = BASE + [flag, value, "--out", out]
    if flag == "--timeout":
        args = BASE[:-2] + [flag, value, "--out", out]
    try:
        r = subprocess.run(["/usr/bin/python3", "-c", helper, binary] + args, capture_output=True,
                           text=True, timeout=RUN_SECONDS)
    except subprocess.TimeoutExpired:
        return "%s %r: ran past %d s" % (flag, value, RUN_SECONDS)
    try:
        signal, status, rss = (int(x) for x in r.stdout.split())
    except ValueError:
        return "%s %r: the helper failed: %s" % (flag, value, r.stderr[-300:])
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    if signal:
        return "%s %r: killed by signal %d: %s" % (flag, value, signal, lines[-1:] or "")
    if status not in (0, 2):
        return "%s %r: exit status %d: %s" % (flag, value, status, lines[-1:] or "")
    if status == 2 and len(lines) != 1:
        return "%s %r: exit 2 with %d lines: %s" % (flag, value, len(lines), lines[:3])
    if rss > MAX_RSS_KIB:
        return "%s %r: peak memory %d MiB" % (flag, value, rss // 1024)
    return None


def main():
    bin_dir = sys.argv[1]
    jobs = 2
    only = []
    rest = sys.argv[2:]
    while rest:
        a = rest.pop(0)
        if a == "--jobs":
            jobs = int(rest.pop(0))
        elif a == "--only":
            only += rest
            rest = []
    binary = os.path.join(bin_dir, "imaginav-navigate")
    cases = [(flag, v) for flag, kind, text in options(binary) for v in values(kind, text)
             if not only or flag in only]
    with tempfile.TemporaryDirectory(prefix="imaginav_sweep_") as tmp:
        def one(i_case):
            i, (flag, value) = i_case
            t0 = time.time()
            failure = measured(binary, flag, value, os.path.join(tmp, "run%d" % i))
            return failure, time.time() - t0, flag, value
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            results = list(pool.map(one, enumerate(cases)))
    failures = [r[0] for r in results if r[0]]
    for f in failures:
        print("FAIL " + f)
    for _, seconds, flag, value in sorted(results, key=lambda r: -r[1])[:8]:
        print("slowest: %s %r %.1f s" % (flag, value, seconds))
    print("option sweep: %d runs of %d options, %d failed"
          % (len(cases), len({c[0] for c in cases}), len(failures)))
    print("%d passed, %d failed" % (len(cases) - len(failures), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
