// The residuals of the timed elastic band (elastic_band.h): each term as a Ceres autodiff functor
// (the definition; tests check each against numeric differentiation), and the cost functions
// the band solves with, which group the terms by the variables they share and give their
// Jacobians analytically (tests check them against the functors' autodiff). Internal to the
// planning module (Ceres stays inside planning/).
#pragma once

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <cmath>
#include <optional>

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

// WrapAngle for doubles without the trigonometry: the angle itself inside [-pi, pi], else its
// remainder of 2 pi (the same angle up to rounding).
inline double WrapAngleFast(double a) {
  return a >= -M_PI && a <= M_PI ? a : std::remainder(a, 2.0 * M_PI);
}

// The sign with which a two-sided hinge(x - max) + hinge(-x - max) grows with x: 1 above max,
// -1 below -max, else 0 (the hinge's derivative, as autodiff takes it at the kink).
inline double TwoSidedSlope(double x, double max) {
  return x - max > 0.0 ? 1.0 : (-x - max > 0.0 ? -1.0 : 0.0);
}

// One segment between poses a, b over step dt: Velocity's two residuals, Kinematics' two and
// TimeStep's one, in that order, with analytic Jacobians (the angle wrap's derivative is 1).
class SegmentCost final : public ceres::SizedCostFunction<5, 3, 3, 1> {
 public:
  SegmentCost(const Velocity& v, const Kinematics& k, const TimeStep& t) : v_(v), k_(k), t_(t) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double *a = p[0], *b = p[1], dt = p[2][0];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double dist = std::sqrt(dx * dx + dy * dy + 1e-12);
    const double v = dist / dt, w = WrapAngleFast(b[2] - a[2]) / dt;
    const double ca = std::cos(a[2]), sa = std::sin(a[2]), cb = std::cos(b[2]), sb = std::sin(b[2]);
    const double fwd = -(dx * ca + dy * sa);
    const double sqrt_w = std::sqrt(t_.w);
    r[0] = v_.wv * Hinge(v - v_.v_max);
    r[1] = v_.ww * (Hinge(w - v_.w_max) + Hinge(-w - v_.w_max));
    r[2] = k_.w_nh * ((ca + cb) * dy - (sa + sb) * dx);
    r[3] = k_.w_fwd * Hinge(fwd);
    r[4] = sqrt_w * dt;
    if (J == nullptr) return true;
    double ja[5][3] = {}, jb[5][3] = {}, jt[5] = {};
    if (v - v_.v_max > 0.0) {
      const double g = v_.wv / (dist * dt);
      ja[0][0] = -g * dx, ja[0][1] = -g * dy, jb[0][0] = g * dx, jb[0][1] = g * dy;
      jt[0] = -v_.wv * v / dt;
    }
    if (const double s = TwoSidedSlope(w, v_.w_max); s != 0.0) {
      ja[1][2] = -s * v_.ww / dt, jb[1][2] = s * v_.ww / dt;
      jt[1] = -s * v_.ww * w / dt;
    }
    const double sc = ca + cb, ss = sa + sb;
    ja[2][0] = k_.w_nh * ss, ja[2][1] = -k_.w_nh * sc, ja[2][2] = k_.w_nh * (-sa * dy - ca * dx);
    jb[2][0] = -k_.w_nh * ss, jb[2][1] = k_.w_nh * sc, jb[2][2] = k_.w_nh * (-sb * dy - cb * dx);
    if (fwd > 0.0) {
      ja[3][0] = k_.w_fwd * ca, ja[3][1] = k_.w_fwd * sa, ja[3][2] = k_.w_fwd * (dx * sa - dy * ca);
      jb[3][0] = -k_.w_fwd * ca, jb[3][1] = -k_.w_fwd * sa;
    }
    jt[4] = sqrt_w;
    for (int i = 0; i < 5; ++i)
      for (int c = 0; c < 3; ++c) {
        if (J[0]) J[0][i * 3 + c] = ja[i][c];
        if (J[1]) J[1][i * 3 + c] = jb[i][c];
      }
    if (J[2])
      for (int i = 0; i < 5; ++i) J[2][i] = jt[i];
    return true;
  }

 private:
  Velocity v_;
  Kinematics k_;
  TimeStep t_;
};

// Acceleration over poses a, b, c and steps dt1, dt2 with analytic Jacobians.
class AccelerationCost final : public ceres::SizedCostFunction<2, 3, 3, 3, 1, 1> {
 public:
  explicit AccelerationCost(const Acceleration& f) : f_(f) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double *a = p[0], *b = p[1], *c = p[2], dt1 = p[3][0], dt2 = p[4][0];
    const double x1 = b[0] - a[0], y1 = b[1] - a[1], x2 = c[0] - b[0], y2 = c[1] - b[1];
    const double d1 = std::sqrt(x1 * x1 + y1 * y1 + 1e-12);
    const double d2 = std::sqrt(x2 * x2 + y2 * y2 + 1e-12);
    const double v1 = d1 / dt1, v2 = d2 / dt2;
    const double w1 = WrapAngleFast(b[2] - a[2]) / dt1, w2 = WrapAngleFast(c[2] - b[2]) / dt2;
    const double half = (dt1 + dt2) * 0.5;
    const double acc = (v2 - v1) / half, alpha = (w2 - w1) / half;
    r[0] = f_.wa * (Hinge(acc - f_.a_max) + Hinge(-acc - f_.a_max));
    r[1] = f_.wal * (Hinge(alpha - f_.alpha_max) + Hinge(-alpha - f_.alpha_max));
    if (J == nullptr) return true;
    double ja[2][3] = {}, jb[2][3] = {}, jc[2][3] = {}, j1[2] = {}, j2[2] = {};
    if (const double s = TwoSidedSlope(acc, f_.a_max); s != 0.0) {
      const double g1 = s * f_.wa / (d1 * dt1 * half), g2 = s * f_.wa / (d2 * dt2 * half);
      ja[0][0] = g1 * x1, ja[0][1] = g1 * y1;
      jb[0][0] = -g2 * x2 - g1 * x1, jb[0][1] = -g2 * y2 - g1 * y1;
      jc[0][0] = g2 * x2, jc[0][1] = g2 * y2;
      j1[0] = s * f_.wa * (v1 / dt1 - 0.5 * acc) / half;
      j2[0] = s * f_.wa * (-v2 / dt2 - 0.5 * acc) / half;
    }
    if (const double s = TwoSidedSlope(alpha, f_.alpha_max); s != 0.0) {
      const double g = s * f_.wal / half;
      ja[1][2] = g / dt1, jb[1][2] = -g / dt2 - g / dt1, jc[1][2] = g / dt2;
      j1[1] = g * (w1 / dt1 - 0.5 * alpha);
      j2[1] = g * (-w2 / dt2 - 0.5 * alpha);
    }
    for (int i = 0; i < 2; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (J[0]) J[0][i * 3 + k] = ja[i][k];
        if (J[1]) J[1][i * 3 + k] = jb[i][k];
        if (J[2]) J[2][i * 3 + k] = jc[i][k];
      }
      if (J[3]) J[3][i] = j1[i];
      if (J[4]) J[4][i] = j2[i];
    }
    return true;
  }

 private:
  Acceleration f_;
};

// One pose's obstacle (two residuals; zero without a distance field) and path (two residuals;
// zero without a path point) terms, with analytic Jacobians through the bicubic field.
class PoseCost final : public ceres::SizedCostFunction<4, 3> {
 public:
  PoseCost(const std::optional<Obstacle>& obstacle, const std::optional<PathPoint>& path)
      : obstacle_(obstacle), path_(path) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double* a = p[0];
    double jr[4][3] = {};
    r[0] = r[1] = r[2] = r[3] = 0.0;
    if (obstacle_) {
      const Obstacle& o = *obstacle_;
      double d, dd_drow, dd_dcol;
      o.field->Evaluate((a[1] - o.oy) / o.res - 0.5, (a[0] - o.ox) / o.res - 0.5, &d, &dd_drow,
                        &dd_dcol);
      r[0] = o.w_obs * Hinge(o.min_dist - d);
      r[1] = o.w_inf * Hinge(o.inflation_dist - d);
      if (o.min_dist - d > 0.0)
        jr[0][0] = -o.w_obs * dd_dcol / o.res, jr[0][1] = -o.w_obs * dd_drow / o.res;
      if (o.inflation_dist - d > 0.0)
        jr[1][0] = -o.w_inf * dd_dcol / o.res, jr[1][1] = -o.w_inf * dd_drow / o.res;
    }
    if (path_) {
      r[2] = path_->w * (a[0] - path_->px);
      r[3] = path_->w * (a[1] - path_->py);
      jr[2][0] = path_->w, jr[3][1] = path_->w;
    }
    if (J && J[0])
      for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) J[0][i * 3 + c] = jr[i][c];
    return true;
  }

 private:
  std::optional<Obstacle> obstacle_;
  std::optional<PathPoint> path_;
};

// One pose's graded cost (the costmap's graded layers in [0, 1], bicubic like the distance
// field): w * cost, so that the squared term pushes the band out of costly cells.
class GradedCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  GradedCost(const Obstacle::Interp* field, double ox, double oy, double res, double w)
      : field_(field), ox_(ox), oy_(oy), res_(res), w_(w) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const double* a = p[0];
    double c, dc_drow, dc_dcol;
    field_->Evaluate((a[1] - oy_) / res_ - 0.5, (a[0] - ox_) / res_ - 0.5, &c, &dc_drow, &dc_dcol);
    r[0] = w_ * c;
    if (J && J[0]) {
      J[0][0] = w_ * dc_dcol / res_;
      J[0][1] = w_ * dc_drow / res_;
      J[0][2] = 0.0;
    }
    return true;
  }

 private:
  const Obstacle::Interp* field_;
  double ox_, oy_, res_, w_;
};

}  // namespace imaginav::planning::band_terms
