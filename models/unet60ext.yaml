name: unet60ext
size: 60
truth: ext
channels: [unknown, free, wall, chair, table]
base: 32
threshold: 0.5
mask_sigma: 40
mask_kernel: 241
dataset:
  file: data/train/dataset.bin
  maps: [scenario1, scenario2, scenario3, scenario4, scenario5]
  samples: 10000
  seed: 1
epochs: 5
init: ""
validation:
  loss: 0.3081203568726778
  iou_raw: 0.86043459788950838
  iou: 0.86485103369936267
train_seconds: 1821.548322007
revision: 3fa9d6c03a14-dirty
