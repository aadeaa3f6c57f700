"""imaginav's Python side (Debian's /usr/bin/python3, PYTHONPATH=python):

  rosbag_writer  the bag writer behind `imaginav-navigate --bag` (docs/ros.md)
  unet           the imagination U-Net as lib/imagination/network_torch.h defines it
  model          a model's metadata, its exported state dict and the post-processing
  check          `python3 -m imaginav.check`: an exported model on a dataset.npz (docs/pytorch.md)
"""
