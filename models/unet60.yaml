name: unet60
size: 60
truth: normal
channels: [unknown, free, wall, chair, table]
base: 32
threshold: 0.59999999999999998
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
  loss: 0.36327453330159187
  iou_raw: 0.7387338834933288
  iou: 0.7908186177635167
train_seconds: 2580.1116294610001
revision: 3fa9d6c03a14-dirty
