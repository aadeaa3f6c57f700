"""Trains imaginav's imagination U-Net in PyTorch, on CPU or CUDA, from a dataset.npz.

A reference starting point that is known to work (docs/pytorch.md), not a second trainer: the
same network (python/imaginav/unet.py), the same loss (the W_alpha-weighted BCE), augmentation
(the 8 symmetries of the square, one per batch) and schedule (Adam, cosine from --lr to --lr-min
per step), validation by map, as imaginav-train. It writes OUT_DIR/state_dict.pt and
OUT_DIR/meta.yaml (with its provenance: trainer, torch version, device, host, dataset), which
`imaginav-model import --from pytorch` turns into a model agent (and calibrates, if asked).

    /usr/bin/python3 python/train.py --data data/npz/dataset.npz --out /tmp/mine \\
        --size 60 --truth ext --epochs 4 --val-maps train0080,train0081
"""
import argparse
import csv
import math
import os
import platform
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
import torch  # noqa: E402
import yaml  # noqa: E402

from imaginav import model as m  # noqa: E402
from imaginav.unet import UNet, centre_crop, one_hot, w_alpha_loss  # noqa: E402


def fail(text):
    sys.stderr.write("train.py: %s\n" % text)
    sys.exit(2)


def symmetry(t, k):
    r = torch.rot90(t, k % 4, (-2, -1))
    return torch.flip(r, (-1,)) if k >= 4 else r


class Parser(argparse.ArgumentParser):
    """argparse with the tools' contract: bad input is one line and exit status 2."""

    def error(self, message):
        fail(message)


BUILT_IN_AGENTS = ("none", "dilate", "oracle")


def safe_name(name):
    """The project's name rule (maps, paths, agents, models): letters, digits, '_', '-', '.',
    not starting with '.', without '__', 1 to 100 characters."""
    ok = all(c.isascii() and (c.isalnum() or c in "_-.") for c in name)
    return ok and 0 < len(name) <= 100 and not name.startswith(".") and "__" not in name


def parse(argv=None):
    ap = Parser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True, help="dataset.npz (imaginav-dataset --format npz)")
    ap.add_argument("--out", required=True, help="folder for state_dict.pt, meta.yaml, train.csv")
    ap.add_argument("--name", help="the model's name [the --out folder's name]")
    ap.add_argument("--size", type=int, default=60, choices=[60, 100], help="output window")
    ap.add_argument("--observation", default="scan", choices=["scan", "memory"])
    ap.add_argument("--observation-size", type=int, default=60, choices=[60, 100])
    ap.add_argument("--truth", default="ext", choices=["normal", "ext"])
    ap.add_argument("--epochs", type=int, default=4)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--lr-min", type=float, default=2e-5)
    ap.add_argument("--val-maps", default="", help="comma-separated map names to validate on")
    ap.add_argument("--exclude-maps", default="", help="map names neither trained nor validated on")
    ap.add_argument("--val-fraction", type=float, default=0.1,
                    help="without --val-maps: the last share of the samples validates, in (0, 1)")
    ap.add_argument("--max-samples", type=int, default=0, help="train on at most this many (0: all)")
    ap.add_argument("--init", help="a state_dict.pt to start from (fine-tuning)")
    ap.add_argument("--seed", type=int, default=1, help="in [0, 2^63 - 1]")
    ap.add_argument("--device", default="auto", help="cpu, cuda, cuda:N or auto (cuda when present)")
    a = ap.parse_args(argv)
    if not 1 <= a.epochs <= 10000 or not 1 <= a.batch <= 1024:
        fail("--epochs must be in [1, 10000] and --batch in [1, 1024]")
    if not (0 < a.lr <= 1 and 0 <= a.lr_min <= a.lr):
        fail("--lr must be in (0, 1] and --lr-min in [0, --lr]")
    if not 0 < a.val_fraction < 1:  # NaN fails too
        fail("--val-fraction %s: must be in (0, 1)" % a.val_fraction)
    if a.max_samples < 0:
        fail("--max-samples %d: must be >= 0 (0: all)" % a.max_samples)
    if not 0 <= a.seed <= 2 ** 63 - 1:
        fail("--seed %d: must be in [0, 2^63 - 1]" % a.seed)
    if a.device not in ("auto", "cpu", "cuda") and not (
            a.device.startswith("cuda:") and a.device[5:].isdigit()):
        fail("--device %s: expected cpu, cuda, cuda:N or auto" % a.device)
    if a.device.startswith("cuda") and not torch.cuda.is_available():
        fail("--device %s: no CUDA device here (torch.cuda.is_available() is false)" % a.device)
    for flag, path in (("--data", a.data), ("--init", a.init)):
        if path is not None and not os.path.isfile(path):
            fail("%s %s: %s" % (flag, path, "not a regular file" if os.path.exists(path)
                                else "no such file"))
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        fail("--out %s: exists and is not a folder" % a.out)
    name = a.name or os.path.basename(os.path.normpath(a.out))
    if not safe_name(name) or name.endswith(".pt"):
        fail("--name %r: a model's name is letters, digits, '_', '-' or '.', not starting with "
             "'.', without '__', 1 to 100 characters, not ending in .pt" % name)
    if name.lower() in BUILT_IN_AGENTS:
        fail("--name %s: the built-in agent %s (in any case); choose another" % (name, name.lower()))
    both = sorted(set(s for s in a.val_maps.split(",") if s)
                  & set(s for s in a.exclude_maps.split(",") if s))
    if both:
        fail("--val-maps and --exclude-maps both name %s" % ", ".join(both))
    return a


def main():
    a = parse()
    try:
        data = np.load(a.data)
        names = [str(n) for n in data["maps"]]
        sample_map = data["map"]
    except (OSError, KeyError, ValueError) as e:
        fail("%s: %s" % (a.data, e))
    window = max(a.size, a.observation_size)
    meta_obs = {"kind": a.observation, "size": a.observation_size}
    if a.observation == "memory":
        meta_obs["memory_s"] = float(data["memory_s"])
    spec = {"size": window, "observation": meta_obs}
    val_maps = [s for s in a.val_maps.split(",") if s]
    excluded = [s for s in a.exclude_maps.split(",") if s]
    for n in val_maps + excluded:
        if n not in names:
            fail("%s: map %s is not in the dataset (it has %s)" % (a.data, n, ", ".join(names)))
    index = np.arange(len(sample_map))
    if val_maps:
        in_val = np.isin(sample_map, [names.index(n) for n in val_maps])
        out = np.isin(sample_map, [names.index(n) for n in excluded])
        train_i, val_i = index[~in_val & ~out], index[in_val]
    else:
        if excluded:
            fail("--exclude-maps needs --val-maps")
        n_val = max(1, int(round(len(index) * a.val_fraction)))
        train_i, val_i = index[:-n_val], index[-n_val:]
    if a.max_samples > 0:
        train_i = train_i[:a.max_samples]
    if len(train_i) == 0 or len(val_i) == 0:
        fail("the split leaves %d training and %d validation samples" % (len(train_i), len(val_i)))
    try:
        x_train = torch.as_tensor(m.inputs(data, spec, train_i))
        x_val = torch.as_tensor(m.inputs(data, spec, val_i))
    except ValueError as e:
        fail("%s: %s" % (a.data, e))
    gt_key = "gt%d%s" % (a.size, "ext" if a.truth == "ext" else "")
    y_train = torch.as_tensor(data[gt_key][train_i]).float().unsqueeze(1)
    y_val = torch.as_tensor(data[gt_key][val_i]).float().unsqueeze(1)

    device = "cuda" if a.device == "auto" and torch.cuda.is_available() else (
        "cpu" if a.device == "auto" else a.device)
    torch.manual_seed(a.seed)
    net = UNet()
    if a.init:
        try:
            net.load_state_dict(torch.load(a.init, map_location="cpu"))
        except (RuntimeError, OSError, EOFError, ValueError, KeyError, TypeError) as e:
            fail("--init %s: not a state dict of this network (%s)"
                 % (a.init, str(e).splitlines()[0] if str(e) else type(e).__name__))
    net.to(device)
    opt = torch.optim.Adam(net.parameters(), lr=a.lr)
    steps = math.ceil(len(train_i) / a.batch)
    total = steps * a.epochs
    rng = np.random.default_rng(a.seed)
    os.makedirs(a.out, exist_ok=True)
    # Epoch 0: the network before training, on the validation samples.
    # Epoch 0 is the network before training: train_loss the first batch's loss before its step.
    # train_eval_loss: the loss on (at most 256 of) the training samples in evaluation mode, the
    # same measure before and after each epoch.
    probe = torch.arange(min(256, len(train_i)))
    v0, i0 = evaluate(net, x_val, y_val, a.size, device)
    t0_loss, _ = evaluate(net, x_train[probe], y_train[probe], a.size, device)
    log = [{"epoch": 0, "lr": a.lr, "train_loss": float("nan"), "train_eval_loss": t0_loss,
            "val_loss": v0, "val_iou": i0, "seconds": 0.0}]
    started = time.time()
    for epoch in range(1, a.epochs + 1):
        t0 = time.time()
        net.train()
        order = rng.permutation(len(train_i))
        loss_sum = 0.0
        for s in range(steps):
            step = (epoch - 1) * steps + s
            lr = a.lr_min + 0.5 * (a.lr - a.lr_min) * (1 + math.cos(math.pi * step / total))
            for g in opt.param_groups:
                g["lr"] = lr
            idx = torch.as_tensor(order[s * a.batch:(s + 1) * a.batch])
            k = int(rng.integers(8))
            labels = symmetry(x_train[idx], k).contiguous().to(device)
            gt = symmetry(y_train[idx], k).contiguous().to(device)
            opt.zero_grad()
            logits = centre_crop(net(one_hot(labels).to(device)), a.size)
            hits = (centre_crop(labels, a.size) >= 3).float().unsqueeze(1)
            loss = w_alpha_loss(logits, gt, hits)
            loss.backward()
            opt.step()
            loss_sum += float(loss)
            if step == 0:
                log[0]["train_loss"] = float(loss)  # the untrained network's, on batch 1
            print("\rtrain.py epoch %d/%d: step %d/%d, loss %.4f" % (epoch, a.epochs, s + 1, steps,
                                                                     loss_sum / (s + 1)),
                  end="", file=sys.stderr, flush=True)
        val_loss, val_iou = evaluate(net, x_val, y_val, a.size, device)
        train_eval, _ = evaluate(net, x_train[probe], y_train[probe], a.size, device)
        row = {"epoch": epoch, "lr": lr, "train_loss": loss_sum / steps,
               "train_eval_loss": train_eval, "val_loss": val_loss, "val_iou": val_iou,
               "seconds": time.time() - t0}
        log.append(row)
        print("\ntrain.py epoch %d: train_loss %.4f val_loss %.4f val_iou %.4f (%.0f s)"
              % (epoch, row["train_loss"], row["val_loss"], row["val_iou"], row["seconds"]),
              file=sys.stderr)
    net.to("cpu")
    name = a.name or os.path.basename(os.path.normpath(a.out))
    meta = {
        "name": name, "size": window, "truth": a.truth, "observation": meta_obs,
        "output": {"size": a.size},
        "channels": ["unknown", "free", "wall", "chair", "table"], "base": 32,
        # The paper's post-processing until `imaginav-model import --calibrate` picks its own.
        "threshold": 0.2, "mask_sigma": 5.0, "mask_kernel": 31,
        "dataset": {"file": os.path.abspath(a.data), "maps": names,
                    "samples": int(len(sample_map)), "seed": int(data["seed"])},
        "epochs": a.epochs, "init": a.init or "",
        "training": {"maps": [n for n in names if n not in val_maps + excluded] if val_maps
                     else names, "excluded_maps": excluded, "samples": int(len(train_i)),
                     "batch": a.batch, "lr": a.lr, "lr_min": a.lr_min, "schedule": "cosine",
                     "seed": a.seed, "precision": "fp32", "threads": torch.get_num_threads(),
                     "augmentation": "8 symmetries of the square"},
        "validation": {"maps": val_maps or names, "samples": int(len(val_i)),
                       "loss": log[-1]["val_loss"], "iou_raw": log[-1]["val_iou"], "iou": 0.0},
        "train_seconds": time.time() - started,
        "provenance": {"trainer": "python/train.py", "torch": str(torch.__version__),
                       "device": device if device == "cpu" else torch.cuda.get_device_name(0),
                       "host": platform.node(), "python": platform.python_version()},
    }
    # A plain dict: libtorch's reader takes no OrderedDict with its _metadata attribute.
    for f, write in (("state_dict.pt", lambda p: torch.save(dict(net.state_dict()), p)),
                     ("meta.yaml", lambda p: open(p, "w").write(yaml.safe_dump(meta, sort_keys=False))),
                     ("train.csv", lambda p: write_log(p, log))):
        tmp = os.path.join(a.out, "." + f + ".tmp")
        write(tmp)
        os.replace(tmp, os.path.join(a.out, f))
    print("train.py: wrote %s/state_dict.pt and meta.yaml (%s, %d epochs on %s)"
          % (a.out, name, a.epochs, device), file=sys.stderr)


def evaluate(net, x, y, size, device):
    """Mean W_alpha loss and pooled IoU (logit > 0) on samples x (labels), y (truths)."""
    net.eval()
    loss, inter, union, batches = 0.0, 0.0, 0.0, 0
    with torch.no_grad():
        for b0 in range(0, len(x), 64):
            labels = x[b0:b0 + 64].to(device)
            gt = y[b0:b0 + 64].to(device)
            logits = centre_crop(net(one_hot(labels).to(device)), size)
            hits = (centre_crop(labels, size) >= 3).float().unsqueeze(1)
            loss += float(w_alpha_loss(logits, gt, hits))
            pred, truth = logits > 0, gt > 0.5
            inter += float((pred & truth).sum())
            union += float((pred | truth).sum())
            batches += 1
    return loss / max(1, batches), inter / union if union else 1.0


def write_log(path, log):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(log[0]))
        w.writeheader()
        w.writerows(log)


if __name__ == "__main__":
    main()
