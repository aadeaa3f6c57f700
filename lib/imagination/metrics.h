// Pixel metrics of an imagination against a ground truth, pooled over many windows.
#pragma once

#include <cstdint>
#include <vector>

namespace imaginav::imagination {

struct Confusion {
  double tp = 0, fp = 0, fn = 0, tn = 0;

  void Add(const std::vector<std::uint8_t>& predicted, const std::vector<std::uint8_t>& truth);
  double Predicted() const { return tp + fp; }
  double IoU() const { return tp + fp + fn > 0 ? tp / (tp + fp + fn) : 1.0; }
  double Precision() const { return tp + fp > 0 ? tp / (tp + fp) : 1.0; }
  double Recall() const { return tp + fn > 0 ? tp / (tp + fn) : 1.0; }
  double F1() const {
    const double p = Precision(), r = Recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
};

// The observed object hits of a label window (0/1) dilated by a disk of `radius` cells
// (radius 0: the hits themselves): the geometric baselines `dilate` and `none`.
std::vector<std::uint8_t> DilatedHits(const std::vector<std::uint8_t>& labels, int size,
                                      int radius);

}  // namespace imaginav::imagination
