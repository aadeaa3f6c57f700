tool: imaginav-eval
revision: 5b3aef513507
options:
  models: [models/unet60.pt, models/unet60ext.pt, models/unet100.pt, models/unet100ext.pt]
  maps: [maps/test/scenario6.yaml, maps/test/scenario7.yaml, maps/test/scenario8.yaml]
  samples: 200
  seed: 7
  out: results/imagination
  examples: 4
  choose-dilate: ~
  max-radius: 12
  threads: 1
  postprocess: ["[calibrated,paper]"]
  mask-sigma: --postprocess's
  mask-kernel: --postprocess's
  precision: fp32
