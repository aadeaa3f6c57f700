"""Models and data between imaginav and PyTorch, with Debian's python3-torch.

Usage: /usr/bin/python3 tests/python/pytorch_test.py BIN_DIR [TEST ...]
Tests: export, import, tampered, arguments, train, npz (all by default).
"""
import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import torch

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin")
MODELS = os.path.join(ROOT, "models")
SHIPPED = sorted(f[:-3] for f in os.listdir(MODELS) if f.endswith(".pt")
                 and os.path.exists(os.path.join(MODELS, f[:-3] + ".yaml")))
ENV = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "python"))
import imaginav.check  # noqa: E402  (the module the command line runs, for in-process checks)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def run(args, expect=0, timeout=900):
    r = subprocess.run(args, capture_output=True, text=True, env=ENV, timeout=timeout)
    check(r.returncode == expect, "%s: status %d (expected %d)\n%s" % (" ".join(args), r.returncode,
                                                                     expect, r.stderr[-2000:]))
    return r


def tool(name, *args, expect=0):
    return run([os.path.join(BIN, "imaginav-" + name)] + list(args), expect)


def dataset(tmp, samples=40, memory=True, seed=3, fmt="both"):
    out = os.path.join(tmp, "data%d" % samples)
    args = ["--maps", os.path.join(ROOT, "maps", "train", "scenario1.yaml"),
            os.path.join(ROOT, "maps", "train", "scenario2.yaml"), "--out", out, "--samples",
            str(samples), "--seed", str(seed), "--format", fmt]
    if memory:
        args += ["--memory-s", "4"]
    tool("dataset", *args)
    return out


def check_in_process(args):
    """`python3 -m imaginav.check ARGS` in this interpreter (torch is imported once, not per
    model): its exit status and its last line."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = imaginav.check.main(args)
    check(status == 0, "imaginav.check %s: status %d\n%s" % (" ".join(args), status,
                                                               out.getvalue()))
    return out.getvalue().strip().splitlines()[-1]


def test_export(tmp):
    """Every shipped model: the Python network on 20 samples equals the C++ Imaginer's raw output
    within 1e-4 (fp32), and the post-processed windows are the same, calibrated and paper. The
    first comparison runs the command line; the others call the same main() in this process."""
    data = dataset(tmp)
    first = True
    for name in SHIPPED:
        out = os.path.join(tmp, "export_" + name)
        tool("model", "export", "--to", "pytorch", os.path.join(MODELS, name + ".pt"), out)
        state = torch.load(os.path.join(out, "state_dict.pt"))
        check(isinstance(state, dict) and "inc.c1.weight" in state, "%s: no state dict" % name)
        for pp in ("calibrated", "paper"):
            pred = os.path.join(tmp, "pred_%s_%s.npz" % (name, pp))
            tool("model", "predict", os.path.join(MODELS, name + ".pt"), data, "--out", pred,
                 "--samples", "20", "--postprocess", pp)
            args = [out, os.path.join(data, "dataset.npz"), "--samples", "20", "--postprocess", pp,
                    "--expect", pred]
            if first:
                last = run([sys.executable, "-m", "imaginav.check"] + args).stdout.strip()
                last = last.splitlines()[-1]
                first = False
            else:
                last = check_in_process(args)
            print("export %s %s: %s" % (name, pp, last))


def test_import(tmp):
    """The exported state dict imported back gives the original's output bit for bit (fp32),
    and the metadata keeps the original's fields and records the import."""
    data = dataset(tmp)
    for name in SHIPPED:
        out = os.path.join(tmp, "export_" + name)
        tool("model", "export", "--to", "pytorch", os.path.join(MODELS, name + ".pt"), out)
        back = os.path.join(tmp, "back", name + "_back.pt")
        tool("model", "import", "--from", "pytorch", os.path.join(out, "state_dict.pt"), "--meta",
             os.path.join(out, "meta.yaml"), "--out", back)
        a, b = os.path.join(tmp, "a.npz"), os.path.join(tmp, "b.npz")
        tool("model", "predict", os.path.join(MODELS, name + ".pt"), data, "--out", a)
        tool("model", "predict", back, data, "--out", b)
        a, b = np.load(a), np.load(b)
        check((a["raw"].view(np.uint32) == b["raw"].view(np.uint32)).all(),
              "%s: the imported model's probabilities differ" % name)
        check((a["occupied"] == b["occupied"]).all(), "%s: the windows differ" % name)
        with open(back[:-3] + ".yaml") as f:
            meta = f.read()
        with open(os.path.join(MODELS, name + ".yaml")) as f:
            original = f.read()
        for line in ("dataset:", "training:", "validation:", "calibration:"):
            check(line in meta, "%s: %s lost in the import" % (name, line))
        check(meta.split("provenance:")[0].replace("name: %s_back" % name, "name: " + name)
              == original, "%s: the metadata changed beyond name and provenance" % name)
        check("imported_from:" in meta, "%s: the import is not recorded" % name)
    print("import: %d models back bit for bit" % len(SHIPPED))


def test_tampered(tmp):
    """A tensor of the wrong shape, a missing tensor, a wrong dtype, an extra tensor, a value
    beyond fp16, a negative running variance: one line each, naming the tensor (and both
    shapes), exit status 2, nothing written."""
    out = os.path.join(tmp, "export")
    tool("model", "export", "--to", "pytorch", os.path.join(MODELS, "unet60.pt"), out)
    state = torch.load(os.path.join(out, "state_dict.pt"))
    cases = {
        "shape": ("inc.c1.weight", lambda d: d.update({"inc.c1.weight": torch.zeros(32, 5, 5, 3)}),
                  ["[32, 5, 5, 3]", "[32, 5, 3, 3]"]),
        "missing": ("u2.b1.running_var", lambda d: d.pop("u2.b1.running_var"), ["missing"]),
        "dtype": ("outc.bias", lambda d: d.update({"outc.bias": d["outc.bias"].double()}),
                  ["Double", "Float"]),
        "extra": ("u9.weight", lambda d: d.update({"u9.weight": torch.zeros(1)}), ["not a tensor"]),
        # Checked in fp16, the arithmetic a model file stores: finite in fp32, not in fp16.
        "fp16": ("outc.bias", lambda d: d.update({"outc.bias": d["outc.bias"] * 0 + 1e6}),
                 ["fp16"]),
        "mean": ("u2.b1.running_mean",
                 lambda d: d.update({"u2.b1.running_mean": d["u2.b1.running_mean"] * 0 + 3e38}),
                 ["fp16"]),
        "variance": ("u2.b1.running_var",
                     lambda d: d.update({"u2.b1.running_var": d["u2.b1.running_var"] * 0 - 1}),
                     ["variance"]),
    }
    for case, (tensor, tamper, words) in cases.items():
        d = dict(state)
        tamper(d)
        path = os.path.join(tmp, case + ".pt")
        torch.save(d, path)
        target = os.path.join(tmp, "models", case + ".pt")
        r = tool("model", "import", "--from", "pytorch", path, "--meta",
                 os.path.join(out, "meta.yaml"), "--out", target, expect=2)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        check(len(lines) == 1 and tensor in lines[0] and all(w in lines[0] for w in words),
              "%s: %s" % (case, lines))
        check(not os.path.exists(target), "%s: a model was written" % case)
        print("tampered %s: %s" % (case, lines[0]))


def test_arguments(tmp):
    """python/train.py validates its arguments like the C++ tools: each odd one is one line and
    exit status 2, never a traceback, and nothing is written."""
    data = os.path.join(dataset(tmp, samples=12, memory=False, fmt="npz"), "dataset.npz")
    out = os.path.join(tmp, "odd")
    open(os.path.join(tmp, "a_file"), "w").close()
    cases = [["--val-fraction", "nan"], ["--val-fraction", "-1"], ["--val-fraction", "1"],
             ["--seed", "-1"], ["--device", "bogus"], ["--max-samples", "-5"],
             ["--init", os.path.join(tmp, "missing.pt")], ["--init", data],
             ["--val-maps", "scenario1", "--exclude-maps", "scenario1"], ["--epochs", "x"],
             ["--epochs", "0"], ["--lr", "nan"], ["--name", "Oracle"], ["--name", "a__b"],
             ["--bogus"], ["--data", os.path.join(tmp, "missing.npz")], ["--data", tmp]]
    train = os.path.join(ROOT, "python", "train.py")
    for extra in cases + [["--out", os.path.join(tmp, "a_file")]]:
        args = ["--data", data, "--out", out, "--epochs", "1"] + extra
        r = run(["/usr/bin/python3", train] + args, expect=2)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        check(len(lines) == 1 and "Traceback" not in r.stderr, "%s: %s" % (extra, r.stderr))
        check(not os.path.exists(os.path.join(out, "state_dict.pt")), "%s: wrote a model" % extra)
        print("arguments %s: %s" % (" ".join(extra), lines[0]))


def test_train(tmp):
    """python/train.py, 1 epoch on 200 exported samples, lowers the loss; its state dict imports
    (calibrated on its validation map) and drives as an agent, and beside a shipped model in an
    experiment, with its provenance in the metadata."""
    data = dataset(tmp, samples=220, memory=False, seed=4, fmt="npz")
    out = os.path.join(tmp, "mine")
    run([sys.executable, os.path.join(ROOT, "python", "train.py"), "--data",
         os.path.join(data, "dataset.npz"), "--out", out, "--epochs", "1", "--val-maps",
         "scenario2", "--max-samples", "200"])
    rows = [l.split(",") for l in open(os.path.join(out, "train.csv")).read().split()]
    head = rows[0]
    first = float(rows[1][head.index("train_loss")])
    after = float(rows[2][head.index("train_loss")])
    check(after < first, "the training loss did not fall: %g -> %g" % (first, after))
    models = os.path.join(tmp, "models")
    os.makedirs(models)
    tool("dataset", "--from", os.path.join(data, "dataset.npz").replace(".npz", ".bin"),
         "--format", "npz", "--out", os.path.join(tmp, "unused"), expect=2)  # no dataset.bin
    bin_data = dataset(tmp, samples=60, memory=False, seed=4, fmt="bin")
    tool("model", "import", "--from", "pytorch", os.path.join(out, "state_dict.pt"), "--meta",
         os.path.join(out, "meta.yaml"), "--out", os.path.join(models, "mine.pt"), "--calibrate",
         bin_data)
    meta = open(os.path.join(models, "mine.yaml")).read()
    check("trainer: python/train.py" in meta and "torch:" in meta, "provenance missing")
    nav = os.path.join(tmp, "nav")
    tool("navigate", "--map", os.path.join(ROOT, "maps", "test", "scenario8.yaml"), "--path", "p2",
         "--agent", "mine", "--models", models, "--out", nav)
    check(",mine," in open(os.path.join(nav, "episode.csv")).read(), "no episode row")
    for f in ("unet60ext.pt", "unet60ext.yaml"):
        shutil.copy(os.path.join(MODELS, f), models)
    exp = os.path.join(tmp, "beside.yaml")
    with open(exp, "w") as f:
        f.write("name: beside\nmaps: [%s]\npaths: {scenario8: [p2]}\nagents: [unet60ext, mine]\n"
                "models: %s\nseeds: [1]\nepisode: {precision: fp32}\n"
                "evaluation: {samples: 10, seed: 7, examples: 1}\n"
                % (os.path.join(ROOT, "maps", "test", "scenario8.yaml"), models))
    tool("experiment", "-e", exp, "--out", os.path.join(tmp, "beside"))
    table = open(os.path.join(tmp, "beside", "episodes.csv")).read()
    check(",mine," in table and ",unet60ext," in table, "the experiment lacks an agent")
    print("train: loss %.4f -> %.4f; imported, calibrated, drove, and ran beside unet60ext"
          % (first, after))


def read_pgm(path):
    data = open(path, "rb").read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    return np.frombuffer(data[len(data) - w * h:], np.uint8).reshape(h, w)


def test_npz(tmp):
    """The npz of a 12-sample dataset equals its dataset.bin sample for sample: against the
    PGM dumps imaginav-dataset writes from the same samples, and --from the .bin gives the same
    arrays as --format npz."""
    out = os.path.join(tmp, "d12")
    tool("dataset", "--maps", os.path.join(ROOT, "maps", "train", "scenario1.yaml"), "--out", out,
         "--samples", "12", "--seed", "9", "--memory-s", "4", "--format", "both", "--dump-pgm",
         "12")
    d = np.load(os.path.join(out, "dataset.npz"))
    note = open(os.path.join(out, "dataset.npz.md")).read()
    check("memory100" in note and "| pose |" in note, "dataset.npz.md lacks the layout")
    check(d["labels"].shape == (12, 60, 60) and d["memory100"].shape == (12, 100, 100),
          "shapes %s" % {k: d[k].shape for k in d.files})
    for i in range(12):
        stem = os.path.join(out, "sample%05d_" % i)
        # PGM row 0 is the grid's top (largest y): flip.
        check((np.flipud(d["labels"][i]) * 60 == read_pgm(stem + "input60.pgm")).all(),
              "sample %d labels" % i)
        for key, pgm in (("scan100", "scan100"), ("memory100", "memory100")):
            check((np.flipud(d[key][i]) * 60 == read_pgm(stem + pgm + ".pgm")).all(),
                  "sample %d %s" % (i, key))
        for key in ("gt60", "gt60ext", "gt100", "gt100ext"):
            check((np.flipud(d[key][i]) * 255 == read_pgm(stem + key + ".pgm")).all(),
                  "sample %d %s" % (i, key))
    check(list(d["maps"]) == ["scenario1"] and (d["map"] == 0).all(), "map index")
    check(float(d["memory_s"]) == 4.0 and int(d["seed"]) == 9, "header")
    conv = os.path.join(tmp, "conv")
    tool("dataset", "--from", out, "--format", "npz", "--out", conv)
    c = np.load(os.path.join(conv, "dataset.npz"))
    check(sorted(c.files) == sorted(d.files), "arrays differ")
    for k in d.files:
        check(np.array_equal(c[k], d[k]), "--from: %s differs" % k)
    print("npz: 12 samples equal their PGM dumps; --from gives the same %d arrays" % len(d.files))


TESTS = {"export": test_export, "import": test_import, "tampered": test_tampered,
         "arguments": test_arguments,
         "train": test_train, "npz": test_npz}


def main():
    names = sys.argv[2:] or list(TESTS)
    failed = []
    for name in names:
        tmp = tempfile.mkdtemp(prefix="imaginav_pytorch_test_")
        try:
            TESTS[name](tmp)
            print("PASS %s" % name)
        except Exception as e:  # report every test, then fail
            print("FAIL %s: %s" % (name, e))
            failed.append(name)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
