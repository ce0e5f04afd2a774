#pragma once
// Prescribed rigid motion of a solid (issue 12, item 4): a translation d(t) and a rotation by an
// angle theta(t) about a centre c (2D: about z; 3D: about a fixed unit axis a), applied to the
// solid as placed in the scene, so that a point x0 of the placed solid is at
//
//   x(t) = c + d(t) + R(theta(t)) (x0 - c)                                                (1)
//
// with velocity v = d'(t) + theta'(t) a x (x - c - d) and acceleration
// a = d''(t) + theta'' a x r + theta'^2 a x (a x r), r = x - c - d (a = z in 2D).
// Each of d and theta is a Signal of time, zero at t = 0 (the solid starts where the scene puts
// it):
//   constant   s(t) = rate t
//   sinusoid   s(t) = amplitude (sin(2 pi t / period + phase) - sin(phase))
//   keyframes  s(t) = the piecewise-linear interpolation of (times, values), held constant
//              before the first and after the last time, minus its value at t = 0
// A Signal is vector-valued (D components for d, one for theta, in radians here; the scene
// gives degrees).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "sph/math/vec.hpp"

namespace sph {

using Vec3d = std::array<double, 3>;  // (as scene.hpp)

/// One function of time with `components` values (see the header).
struct Signal {
  enum class Kind { None, Constant, Sinusoid, Keyframes };
  Kind kind = Kind::None;
  int components = 1;
  std::vector<double> rate;       ///< Constant: per component, per second
  std::vector<double> amplitude;  ///< Sinusoid: per component
  double period = 1;              ///< Sinusoid: s, > 0
  double phase = 0;               ///< Sinusoid: radians
  std::vector<double> times;      ///< Keyframes: s, strictly increasing
  std::vector<double> values;     ///< Keyframes: times.size() x components, row by row

  bool active() const { return kind != Kind::None; }

  /// s(t), s'(t), s''(t) of component k (s(0) = 0; keyframes have s'' = 0 between the times).
  double value(double t, int k) const { return raw(t, k) - raw(0, k); }
  double rateAt(double t, int k) const {
    switch (kind) {
      case Kind::Constant:
        return rate[static_cast<std::size_t>(k)];
      case Kind::Sinusoid: {
        const double w = 2 * M_PI / period;
        return amplitude[static_cast<std::size_t>(k)] * w * std::cos(w * t + phase);
      }
      case Kind::Keyframes: {
        const std::size_t n = times.size();
        if (n < 2 || t < times[0] || t >= times[n - 1]) return 0;
        const std::size_t j = segment(t);
        return (at(j + 1, k) - at(j, k)) / (times[j + 1] - times[j]);
      }
      default:
        return 0;
    }
  }
  double accelerationAt(double t, int k) const {
    if (kind != Kind::Sinusoid) return 0;
    const double w = 2 * M_PI / period;
    return -amplitude[static_cast<std::size_t>(k)] * w * w * std::sin(w * t + phase);
  }
  /// The largest |s'(t)| of component k over all t.
  double maxRate(int k) const {
    switch (kind) {
      case Kind::Constant:
        return std::abs(rate[static_cast<std::size_t>(k)]);
      case Kind::Sinusoid:
        return std::abs(amplitude[static_cast<std::size_t>(k)]) * 2 * M_PI / period;
      case Kind::Keyframes: {
        double m = 0;
        for (std::size_t j = 0; j + 1 < times.size(); ++j)
          m = std::max(m, std::abs(at(j + 1, k) - at(j, k)) / (times[j + 1] - times[j]));
        return m;
      }
      default:
        return 0;
    }
  }

 private:
  double at(std::size_t j, int k) const { return values[j * static_cast<std::size_t>(components) + k]; }
  /// The keyframe interval [times[j], times[j + 1]) holding t (times[0] <= t < times.back()).
  std::size_t segment(double t) const {
    std::size_t j = 0;
    while (j + 2 < times.size() && t >= times[j + 1]) ++j;
    return j;
  }
  double raw(double t, int k) const {
    switch (kind) {
      case Kind::Constant:
        return rate[static_cast<std::size_t>(k)] * t;
      case Kind::Sinusoid:
        return amplitude[static_cast<std::size_t>(k)] * std::sin(2 * M_PI * t / period + phase);
      case Kind::Keyframes: {
        const std::size_t n = times.size();
        if (n == 0) return 0;
        if (t <= times[0]) return at(0, k);
        if (t >= times[n - 1]) return at(n - 1, k);
        const std::size_t j = segment(t);
        const double f = (t - times[j]) / (times[j + 1] - times[j]);
        return at(j, k) + f * (at(j + 1, k) - at(j, k));
      }
      default:
        return 0;
    }
  }
};

/// The rigid motion (1) of one solid.
template <int D>
struct Motion {
  Signal translation;   ///< D components, m
  Signal rotation;      ///< one component, radians
  Vec3d center{};       ///< c, m
  Vec3d axis{0, 0, 1};  ///< 3D: unit rotation axis (2D: z)

  bool moves() const { return translation.active() || rotation.active(); }

  /// The pose at time t: x(t) = c + d + R (x0 - c).
  struct Pose {
    Vec3d c{}, d{}, a{0, 0, 1};
    double theta = 0, omega = 0, alpha = 0;  ///< rad, rad/s, rad/s^2
    Vec3d v{}, acc{};                        ///< d', d''
  };
  Pose pose(double t) const {
    Pose p;
    p.c = center, p.a = D == 2 ? Vec3d{0, 0, 1} : axis;
    for (int k = 0; k < D; ++k) {
      p.d[k] = translation.active() ? translation.value(t, k) : 0;
      p.v[k] = translation.active() ? translation.rateAt(t, k) : 0;
      p.acc[k] = translation.active() ? translation.accelerationAt(t, k) : 0;
    }
    if (rotation.active()) {
      p.theta = rotation.value(t, 0), p.omega = rotation.rateAt(t, 0), p.alpha = rotation.accelerationAt(t, 0);
    }
    return p;
  }
  /// R(theta) u (Rodrigues' formula about the pose's axis).
  static Vec3d rotate(const Pose& p, const Vec3d& u, double theta) {
    const double cs = std::cos(theta), sn = std::sin(theta);
    const Vec3d& a = p.a;
    const Vec3d axu = cross(a, u);
    const double au = a[0] * u[0] + a[1] * u[1] + a[2] * u[2];
    Vec3d out;
    for (int k = 0; k < 3; ++k) out[k] = u[k] * cs + axu[k] * sn + a[k] * au * (1 - cs);
    return out;
  }
  static Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static Vec3d lift(const Vec<D>& x) {
    Vec3d o{};
    for (int k = 0; k < D; ++k) o[k] = double(x[k]);
    return o;
  }
  static Vec<D> drop(const Vec3d& x) {
    Vec<D> o;
    for (int k = 0; k < D; ++k) o[k] = static_cast<Real>(x[k]);
    return o;
  }
  /// Where the placed solid's point x0 is at pose p, eq. (1).
  static Vec<D> place(const Pose& p, const Vec<D>& x0) {
    Vec3d r = lift(x0);
    for (int k = 0; k < 3; ++k) r[k] -= p.c[k];
    r = rotate(p, r, p.theta);
    for (int k = 0; k < 3; ++k) r[k] += p.c[k] + p.d[k];
    return drop(r);
  }
  /// The placed solid's point that is at x at pose p (the inverse of place).
  static Vec<D> unplace(const Pose& p, const Vec<D>& x) {
    Vec3d r = lift(x);
    for (int k = 0; k < 3; ++k) r[k] -= p.c[k] + p.d[k];
    r = rotate(p, r, -p.theta);
    for (int k = 0; k < 3; ++k) r[k] += p.c[k];
    return drop(r);
  }
  /// A direction (a normal) of the placed solid at pose p.
  static Vec<D> turn(const Pose& p, const Vec<D>& n0) { return drop(rotate(p, lift(n0), p.theta)); }
  /// Velocity and acceleration of the solid's material at x (a point of the moved solid) at pose p.
  static Vec<D> velocityAt(const Pose& p, const Vec<D>& x) {
    Vec3d r = lift(x);
    for (int k = 0; k < 3; ++k) r[k] -= p.c[k] + p.d[k];
    const Vec3d w = cross(p.a, r);
    Vec3d v;
    for (int k = 0; k < 3; ++k) v[k] = p.v[k] + p.omega * w[k];
    return drop(v);
  }
  static Vec<D> accelerationAt(const Pose& p, const Vec<D>& x) {
    Vec3d r = lift(x);
    for (int k = 0; k < 3; ++k) r[k] -= p.c[k] + p.d[k];
    const Vec3d ar = cross(p.a, r), aar = cross(p.a, ar);
    Vec3d acc;
    for (int k = 0; k < 3; ++k) acc[k] = p.acc[k] + p.alpha * ar[k] + p.omega * p.omega * aar[k];
    return drop(acc);
  }
  /// A bound on the speed of any point within `radius` of the centre's path over all t.
  double maxSpeed(double radius) const {
    double v2 = 0;
    for (int k = 0; k < D; ++k) {
      const double r = translation.active() ? translation.maxRate(k) : 0;
      v2 += r * r;
    }
    return std::sqrt(v2) + (rotation.active() ? rotation.maxRate(0) : 0) * radius;
  }
};

}  // namespace sph
