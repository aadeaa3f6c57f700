"""A model's metadata (models/NAME.yaml) and state dict, and its post-processing.

The post-processing is the project's (lib/imagination/imaginer.cpp), with OpenCV's own
functions (Debian's python3-opencv), so the windows come out the same:
  calibrated  the metadata's mask (a Gaussian of mask_sigma over the observed object hits, zero
              outside the window, scaled to peak 1; none when mask_kernel is 0) and threshold
  paper       the hits dilated by a 6 x 6 square, blurred by a 31 x 31 Gaussian of sigma 5 px
              (reflecting border), not rescaled; threshold 0.2
  none        no mask; threshold 0.5
A cell is occupied where mask x probability > threshold.
"""
import os

import numpy as np
import torch
import yaml

from .unet import UNet, centre_crop, one_hot  # noqa: F401 (centre_crop for callers)


def load_meta(path):
    with open(path) as f:
        meta = yaml.safe_load(f)
    if not isinstance(meta, dict) or "size" not in meta:
        raise ValueError("%s: not a model's metadata (no size)" % path)
    return meta


def observation(meta):
    """(kind, size, memory_s) the model sees; the paper's models: the current scan, 60."""
    o = meta.get("observation") or {}
    return o.get("kind", "scan"), int(o.get("size", 60)), float(o.get("memory_s", 0.0))


def output_size(meta):
    return int((meta.get("output") or {}).get("size", meta["size"]))


def load(folder):
    """An exported model folder (state_dict.pt, meta.yaml) -> (UNet in eval mode, meta)."""
    meta = load_meta(os.path.join(folder, "meta.yaml"))
    net = UNet(len(meta.get("channels", [0] * 5)), int(meta.get("base", 32)))
    net.load_state_dict(torch.load(os.path.join(folder, "state_dict.pt")))
    net.eval()
    return net, meta


def inputs(data, meta, index):
    """The labels the model sees for dataset samples `index` of an imaginav dataset.npz, in its
    network window (as DatasetSample::Observation)."""
    kind, size, memory_s = observation(meta)
    window = int(meta["size"])
    if kind == "memory" and abs(float(data["memory_s"]) - memory_s) > 1e-9:
        raise ValueError("the dataset's memory is %g s, the model's %g s"
                         % (float(data["memory_s"]), memory_s))
    if kind == "scan" and size == 60:
        obs = data["labels"][index]
    else:
        key = "scan100" if kind == "scan" else "memory100"
        if key not in data:
            raise ValueError("the dataset holds no history (imaginav-dataset --memory-s)")
        obs = data[key][index]
        if size == 60:
            obs = obs[:, 20:80, 20:80]
    if obs.shape[-1] < window:  # embed in unknown cells
        pad = (window - obs.shape[-1]) // 2
        obs = np.pad(obs, ((0, 0), (pad, pad), (pad, pad)))
    return np.ascontiguousarray(obs)


def probabilities(net, labels):
    """Sigmoid of the network on uint8 labels n x S x S, as float32 n x S x S."""
    with torch.no_grad():
        return torch.sigmoid(net(one_hot(labels)))[:, 0].numpy()


def post_process(meta, labels, raw, postprocess="calibrated"):
    """(mask, occupied) of raw probabilities n x S x S for their labels, cut to the output."""
    import cv2
    if postprocess == "paper":
        threshold, sigma, kernel = 0.2, 5.0, 31
    elif postprocess == "none":
        threshold, sigma, kernel = 0.5, 0.0, 0
    else:
        threshold = float(meta["threshold"])
        kernel = int(meta.get("mask_kernel", 31))
        sigma = float(meta.get("mask_sigma", 5.0)) if kernel else 0.0
    masks, occupied = [], []
    for lab, p in zip(labels, raw):
        # Grids are rows y, columns x: the same array layout as the C++ HitImage (row iy).
        hits = ((lab == 3) | (lab == 4)).astype(np.float32)
        if kernel == 0:
            mask = np.ones_like(p, dtype=np.float32)
        elif postprocess == "paper":
            dil = cv2.dilate(hits, np.ones((6, 6), np.uint8))
            mask = cv2.GaussianBlur(dil, (kernel, kernel), sigma, sigmaY=sigma)
        else:
            blurred = cv2.GaussianBlur(hits, (kernel, kernel), sigma, sigmaY=sigma,
                                       borderType=cv2.BORDER_CONSTANT)
            peak = float(blurred.max())
            # Divided in double precision, then rounded, as the C++ does.
            mask = ((blurred.astype(np.float64) / peak).astype(np.float32) if peak > 0
                    else np.zeros_like(blurred))
        result = (p.astype(np.float32) * mask).astype(np.float32)
        masks.append(mask)
        occupied.append((result.astype(np.float64) > threshold).astype(np.uint8))
    out = output_size(meta)
    crop = lambda a: np.ascontiguousarray(centre_crop(np.stack(a), out))
    return crop(masks), crop(occupied)
