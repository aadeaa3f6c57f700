"""Runs an exported model (imaginav-model export) on the samples of a dataset.npz.

    python3 -m imaginav.check MODEL_DIR DATASET.npz [--samples N] [--postprocess P]
                              [--out PRED.npz] [--expect EXPECTED.npz]

Prints the pooled IoU of the post-processed windows against the model's truth. --out writes the
raw probabilities (`raw`, float32 n x O x O, the output window's part) and the post-processed
windows (`occupied`, uint8 n x O x O in the output window). --expect compares with such a file
(from the C++ Imaginer, say): the raw probabilities within 1e-4 and the windows cell for cell;
exit status 1 when they differ. Exit status 2 on bad input, with one line.
"""
import argparse
import sys

import numpy as np

from . import model as m


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m imaginav.check", description=__doc__.split("\n")[0])
    ap.add_argument("model_dir")
    ap.add_argument("dataset")
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--postprocess", default="calibrated", choices=["calibrated", "paper", "none"])
    ap.add_argument("--out")
    ap.add_argument("--expect")
    a = ap.parse_args(argv)
    try:
        net, meta = m.load(a.model_dir)
        data = np.load(a.dataset)
        n = min(a.samples, data["labels"].shape[0])
        if n < 1:
            raise ValueError("--samples must be at least 1")
        index = np.arange(n)
        labels = m.inputs(data, meta, index)
    except (OSError, ValueError, KeyError, RuntimeError) as e:
        sys.stderr.write("imaginav.check: %s\n" % e)
        return 2
    raw = m.probabilities(net, labels)
    _, occupied = m.post_process(meta, labels, raw, a.postprocess)
    out = m.output_size(meta)
    raw = np.ascontiguousarray(m.centre_crop(raw, out))
    truth = data[("gt%d" % out) + ("ext" if meta.get("truth") == "ext" else "")][index]
    inter = float(np.logical_and(occupied > 0, truth > 0).sum())
    union = float(np.logical_or(occupied > 0, truth > 0).sum())
    print("%s on %d samples: IoU %.4f (%s)" % (meta.get("name", a.model_dir), n,
                                               inter / union if union else 1.0, a.postprocess))
    if a.out:
        np.savez(a.out, raw=raw, occupied=occupied)
    if a.expect:
        e = np.load(a.expect)
        worst = float(np.abs(e["raw"] - raw).max())
        cells = int((e["occupied"] != occupied).sum())
        print("against %s: largest probability difference %.2e, %d cells differ"
              % (a.expect, worst, cells))
        if worst > 1e-4 or cells:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
