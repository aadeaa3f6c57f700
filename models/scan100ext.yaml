name: scan100ext
size: 100
truth: ext
observation: {kind: scan, size: 100}
output: {size: 100}
channels: [unknown, free, wall, chair, table]
base: 32
threshold: 0.59999999999999998
mask_sigma: 0
mask_kernel: 0
dataset:
  file: data/history/dataset.bin
  maps: [scenario1, scenario2, scenario3, scenario4, scenario5, train0000, train0001, train0002, train0003, train0004, train0005, train0006, train0007, train0008, train0009, train0010, train0011, train0012, train0013, train0014, train0015, train0016, train0017, train0018, train0019, train0020, train0021, train0022, train0023, train0024, train0025, train0026, train0027, train0028, train0029, train0030, train0031, train0032, train0033, train0034, train0035, train0036, train0037, train0038, train0039, train0040, train0041, train0042, train0043, train0044, train0045, train0046, train0047, train0048, train0049, train0050, train0051, train0052, train0053, train0054, train0055, train0056, train0057, train0058, train0059, train0060, train0061, train0062, train0063, train0064, train0065, train0066, train0067, train0068, train0069, train0070, train0071, train0072, train0073, train0074, train0075, train0076, train0077, train0078, train0079, train0080, train0081, train0082, train0083, train0084, train0085, train0086, train0087, train0088, train0089, train0090, train0091, train0092, train0093, train0094, train0095, train0096, train0097, train0098, train0099]
  samples: 30000
  seed: 5
  hash: 7828e0ab238690f4
epochs: 1
init: models/unet100ext.pt
training:
  maps: [scenario1, scenario2, scenario3, scenario4, scenario5, train0000, train0001, train0002, train0003, train0004, train0005, train0006, train0007, train0008, train0009, train0010, train0011, train0012, train0013, train0014, train0015, train0016, train0017, train0018, train0019, train0020, train0021, train0022, train0023, train0024, train0025, train0026, train0027, train0028, train0029, train0030, train0031, train0032, train0033, train0034, train0035, train0036, train0037, train0038, train0039, train0040, train0041, train0042, train0043, train0044, train0045, train0046, train0047, train0048, train0049, train0050, train0051, train0052, train0053, train0054, train0055, train0056, train0057, train0058, train0059, train0060, train0061, train0062, train0063, train0064, train0065, train0066, train0067, train0068, train0069, train0070, train0071, train0072, train0073, train0074, train0075, train0076, train0077, train0078, train0079]
  excluded_maps: [train0080, train0081, train0082, train0083, train0084, train0085, train0086, train0087, train0088, train0089]
  samples: 8000
  batch: 16
  lr: 0.00020000000000000001
  lr_min: 2.0000000000000002e-05
  schedule: cosine
  seed: 14
  precision: bf16
  threads: 1
  augmentation: 8 symmetries of the square
validation:
  maps: [train0090, train0091, train0092, train0093, train0094, train0095, train0096, train0097, train0098, train0099]
  samples: 1000
  loss: 0.35116229578852654
  iou_raw: 0.83078827041584991
  iou: 0.83911466643186106
calibration:
  revision: 8f5278d1440c
  sigmas: [0, 5, 10, 20, 40]
  thresholds: [0.0050000000000000001, 0.01, 0.02, 0.029999999999999999, 0.050000000000000003, 0.070000000000000007, 0.10000000000000001, 0.14999999999999999, 0.20000000000000001, 0.25, 0.29999999999999999, 0.34999999999999998, 0.40000000000000002, 0.45000000000000001, 0.5, 0.59999999999999998, 0.69999999999999996, 0.80000000000000004, 0.90000000000000002]
  paper_iou: 0.45037230322391736
  none_iou: 0.83079970853580809
train_seconds: 587.994280656
revision: 8f5278d1440c
