// The residuals of the timed elastic band (elastic_band.h) as Ceres autodiff functors. Internal
// to the planning module (Ceres stays inside planning/); tests check each against numeric
// differentiation.
#pragma once

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <cmath>

namespace imaginav::planning::band_terms {

// A differentiable max(0, x) would be smoother, but TEB's hinges are exactly this one-sided
// penalty; Ceres handles the kink.
template <typename T>
T Hinge(const T& x) {
  return x > T(0) ? x : T(0);
}

template <typename T>
T WrapAngle(const T& a) {
  using std::atan2, std::sin, std::cos;
  return atan2(sin(a), cos(a));
}

// Velocity between poses a, b over dt: hinge(|v| - v_max), hinge(|w| - w_max).
struct Velocity {
  double v_max, w_max, wv, ww;
  template <typename T>
  bool operator()(const T* a, const T* b, const T* dt, T* r) const {
    using std::sqrt;
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T dist = sqrt(dx * dx + dy * dy + T(1e-12));
    const T v = dist / dt[0];
    const T w = WrapAngle(b[2] - a[2]) / dt[0];
    r[0] = T(wv) * Hinge(v - T(v_max));
    r[1] = T(ww) * (Hinge(w - T(w_max)) + Hinge(-w - T(w_max)));
    return true;
  }
};

// Acceleration over poses a, b, c and steps dt1, dt2.
struct Acceleration {
  double a_max, alpha_max, wa, wal;
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, const T* dt1, const T* dt2, T* r) const {
    using std::sqrt;
    const T d1 = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + T(1e-12));
    const T d2 = sqrt((c[0] - b[0]) * (c[0] - b[0]) + (c[1] - b[1]) * (c[1] - b[1]) + T(1e-12));
    const T v1 = d1 / dt1[0], v2 = d2 / dt2[0];
    const T w1 = WrapAngle(b[2] - a[2]) / dt1[0], w2 = WrapAngle(c[2] - b[2]) / dt2[0];
    const T half = (dt1[0] + dt2[0]) * T(0.5);
    const T acc = (v2 - v1) / half, alpha = (w2 - w1) / half;
    r[0] = T(wa) * (Hinge(acc - T(a_max)) + Hinge(-acc - T(a_max)));
    r[1] = T(wal) * (Hinge(alpha - T(alpha_max)) + Hinge(-alpha - T(alpha_max)));
    return true;
  }
};

// Differential-drive kinematics between poses a, b.
struct Kinematics {
  double w_nh, w_fwd;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos, std::sin;
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    r[0] = T(w_nh) * ((cos(a[2]) + cos(b[2])) * dy - (sin(a[2]) + sin(b[2])) * dx);
    r[1] = T(w_fwd) * Hinge(-(dx * cos(a[2]) + dy * sin(a[2])));
    return true;
  }
};

// Time optimality: sqrt(w) dT, squared by the solver into w dT^2.
struct TimeStep {
  double w;
  template <typename T>
  bool operator()(const T* dt, T* r) const {
    r[0] = T(std::sqrt(w)) * dt[0];
    return true;
  }
};

// Pull toward a fixed path point.
struct PathPoint {
  double px, py, w;
  template <typename T>
  bool operator()(const T* a, T* r) const {
    r[0] = T(w) * (a[0] - T(px));
    r[1] = T(w) * (a[1] - T(py));
    return true;
  }
};

// Obstacle clearance from a bicubic distance field: grid rows = y cells, columns = x cells,
// cell centres at integer coordinates.
struct Obstacle {
  using Interp = ceres::BiCubicInterpolator<ceres::Grid2D<double, 1>>;
  const Interp* field;
  double ox, oy, res;  // origin of cell (0, 0)'s corner and the resolution
  double min_dist, inflation_dist, w_obs, w_inf;
  template <typename T>
  bool operator()(const T* a, T* r) const {
    const T col = (a[0] - T(ox)) / T(res) - T(0.5);
    const T row = (a[1] - T(oy)) / T(res) - T(0.5);
    T d;
    field->Evaluate(row, col, &d);
    r[0] = T(w_obs) * Hinge(T(min_dist) - d);
    r[1] = T(w_inf) * Hinge(T(inflation_dist) - d);
    return true;
  }
};

}  // namespace imaginav::planning::band_terms
