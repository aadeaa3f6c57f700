name: unet100
size: 100
truth: normal
channels: [unknown, free, wall, chair, table]
base: 32
threshold: 0.40000000000000002
mask_sigma: 40
mask_kernel: 241
dataset:
  file: data/train/dataset.bin
  maps: [scenario1, scenario2, scenario3, scenario4, scenario5]
  samples: 10000
  seed: 1
epochs: 2
init: models/unet60.pt
validation:
  loss: 0.70981231927871702
  iou_raw: 0.59194804966988346
  iou: 0.61747585750934209
train_seconds: 1180.827873421
revision: 0d706b4fbc6a-dirty
