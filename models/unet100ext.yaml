name: unet100ext
size: 100
truth: ext
channels: [unknown, free, wall, chair, table]
base: 32
threshold: 0.29999999999999999
mask_sigma: 40
mask_kernel: 241
dataset:
  file: data/train/dataset.bin
  maps: [scenario1, scenario2, scenario3, scenario4, scenario5]
  samples: 10000
  seed: 1
epochs: 2
init: models/unet60ext.pt
validation:
  loss: 0.58109210729599003
  iou_raw: 0.71762600438894786
  iou: 0.72788805404431567
train_seconds: 1478.0713762559999
revision: 81401f200188-dirty
