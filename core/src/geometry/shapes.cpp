#include "sph/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>

#include "checks.hpp"

namespace sph {

using namespace geometry_detail;

namespace {

constexpr Real kInf = std::numeric_limits<Real>::infinity();

/// Componentwise sign with sign(0) = +1.
template <int D>
Vec<D> signOf(const Vec<D>& v) {
  Vec<D> s;
  for (int k = 0; k < D; ++k) s[k] = v[k] < 0 ? Real(-1) : Real(1);
  return s;
}

/// Bounds of the capped cylinder with centre c, unit axis a, radius r, half height hh: the hull
/// of its two end discs; a disc of radius r with unit normal a spans r sqrt(1 - a_k^2) along k.
Aabb<3> cylinderBounds(const Vec<3>& c, const Vec<3>& a, Real r, Real hh) {
  Vec<3> e;
  for (int k = 0; k < 3; ++k) e[k] = std::abs(a[k]) * hh + r * std::sqrt(std::max(Real(0), 1 - a[k] * a[k]));
  return Aabb<3>::of(c - e, c + e);
}

/// Bounds of {x : (x - p).n <= 0} for unit n: finite on one side only along an axis n is
/// parallel to, everything otherwise.
template <int D>
Aabb<D> halfSpaceBounds(const Vec<D>& p, const Vec<D>& n) {
  Aabb<D> b = Aabb<D>::everything();
  for (int k = 0; k < D; ++k) {
    bool alongK = true;
    for (int j = 0; j < D; ++j)
      if (j != k && n[j] != 0) alongK = false;
    if (!alongK) continue;
    if (n[k] > 0) b.max[k] = p[k];
    if (n[k] < 0) b.min[k] = p[k];
  }
  return b;
}

}  // namespace

template <int D>
Aabb<D> Shape<D>::placedBounds(const Similarity<D>& T) const {
  const Aabb<D> b = bounds();
  if (!b.bounded()) return Aabb<D>::everything();
  Aabb<D> out;
  for (int corner = 0; corner < (1 << D); ++corner) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = (corner >> k) & 1 ? b.max[k] : b.min[k];
    out.extend(T.toWorld(x));
  }
  return out;
}

template class Shape<2>;
template class Shape<3>;

// --- Box ---------------------------------------------------------------------------------------

template <int D>
Box<D>::Box(const Vec<D>& min, const Vec<D>& max) {
  requireFinite(min, "min");
  requireFinite(max, "max");
  for (int k = 0; k < D; ++k)
    if (!(max[k] > min[k]))
      throw GeometryError("max",
                          "must be > min on every axis, got min " + formatPoint(min) + " and max " + formatPoint(max));
  min_ = min;
  max_ = max;
  center_ = (min + max) * Real(0.5);
  half_ = (max - min) * Real(0.5);
}

template <int D>
Real Box<D>::distance(const Vec<D>& x) const {
  const Vec<D> q = glm::abs(x - center_) - half_;
  Real inner = q[0];
  for (int k = 1; k < D; ++k) inner = std::max(inner, q[k]);
  return glm::length(glm::max(q, Vec<D>(0))) + std::min(inner, Real(0));
}

template <int D>
Vec<D> Box<D>::normal(const Vec<D>& x) const {
  const Vec<D> r = x - center_;
  const Vec<D> q = glm::abs(r) - half_;
  const Vec<D> out = glm::max(q, Vec<D>(0));
  const Real l = glm::length(out);
  if (l > 0) return signOf<D>(r) * out / l;  // outside: towards the nearest face, edge or corner
  int k = 0;                                 // inside: the nearest face is the one of the largest q
  for (int j = 1; j < D; ++j)
    if (q[j] > q[k]) k = j;
  Vec<D> n(0);
  n[k] = r[k] < 0 ? Real(-1) : Real(1);
  return n;
}

template <int D>
Real Box<D>::volume() const {
  return Aabb<D>::of(min_, max_).volume();
}

template <int D>
bool Box<D>::hasFaceNormalTo(const Vec<D>& dir, Real tol) const {
  for (int k = 0; k < D; ++k)
    if (1 - std::abs(dir[k]) < tol) return true;
  return false;
}

// --- Sphere ------------------------------------------------------------------------------------

template <int D>
Sphere<D>::Sphere(const Vec<D>& center, Real radius) : center_(center), radius_(radius) {
  requireFinite(center, "center");
  requirePositive(radius, "radius");
}

template <int D>
Real Sphere<D>::distance(const Vec<D>& x) const {
  return glm::length(x - center_) - radius_;
}

template <int D>
Vec<D> Sphere<D>::normal(const Vec<D>& x) const {
  const Vec<D> r = x - center_;
  const Real l = glm::length(r);
  if (l > 0) return r / l;
  Vec<D> n(0);
  n[0] = 1;  // the centre: every direction is nearest
  return n;
}

template <int D>
Aabb<D> Sphere<D>::placedBounds(const Similarity<D>& T) const {
  const Vec<D> c = T.toWorld(center_);
  const Real r = T.scale() * radius_;
  return Aabb<D>::of(c - Vec<D>(r), c + Vec<D>(r));
}

template <int D>
Real Sphere<D>::volume() const {
  if constexpr (D == 2)
    return kPi * radius_ * radius_;
  else
    return Real(4) / 3 * kPi * radius_ * radius_ * radius_;
}

// --- Cylinder ----------------------------------------------------------------------------------

Cylinder::Cylinder(const Vec<3>& center, Real radius, Real height, const Vec<3>& axis) {
  requireFinite(center, "center");
  requirePositive(radius, "radius");
  requirePositive(height, "height");
  requireDirection(axis, "axis");
  center_ = center;
  axis_ = unitDirection(axis);
  radius_ = radius;
  halfHeight_ = height / 2;
}

Real Cylinder::distance(const Vec<3>& x) const {
  const Vec<3> r = x - center_;
  const Real h = dot<3>(r, axis_);
  const Real rho = glm::length(r - h * axis_);
  const Real q1 = rho - radius_, q2 = std::abs(h) - halfHeight_;
  return std::hypot(std::max(q1, Real(0)), std::max(q2, Real(0))) + std::min(std::max(q1, q2), Real(0));
}

Vec<3> Cylinder::normal(const Vec<3>& x) const {
  const Vec<3> r = x - center_;
  const Real h = dot<3>(r, axis_);
  const Vec<3> radial = r - h * axis_;
  const Real rho = glm::length(radial);
  Vec<3> u;  // unit radial direction; on the axis any perpendicular of the axis
  if (rho > 0) {
    u = radial / rho;
  } else {
    const Vec<3> t = std::abs(axis_[0]) < Real(0.9) ? Vec<3>(1, 0, 0) : Vec<3>(0, 1, 0);
    u = glm::normalize(glm::cross(axis_, t));
  }
  const Vec<3> v = (h < 0 ? Real(-1) : Real(1)) * axis_;
  const Real q1 = rho - radius_, q2 = std::abs(h) - halfHeight_;
  if (q1 > 0 || q2 > 0) {
    const Real a = std::max(q1, Real(0)), b = std::max(q2, Real(0));
    return (a * u + b * v) / std::hypot(a, b);
  }
  return q1 > q2 ? u : v;
}

Aabb<3> Cylinder::bounds() const {
  return cylinderBounds(center_, axis_, radius_, halfHeight_);
}

Aabb<3> Cylinder::placedBounds(const Similarity<3>& T) const {
  return cylinderBounds(T.toWorld(center_), glm::normalize(T.rotate(axis_)), T.scale() * radius_,
                        T.scale() * halfHeight_);
}

Real Cylinder::volume() const {
  return kPi * radius_ * radius_ * 2 * halfHeight_;
}

bool Cylinder::hasFaceNormalTo(const Vec<3>& dir, Real tol) const {
  return 1 - std::abs(dot<3>(axis_, dir)) < tol;
}

// --- HalfSpace ---------------------------------------------------------------------------------

template <int D>
HalfSpace<D>::HalfSpace(const Vec<D>& point, const Vec<D>& normal) {
  requireFinite(point, "point");
  requireDirection(normal, "normal");
  point_ = point;
  normal_ = unitDirection(normal);
}

template <int D>
Aabb<D> HalfSpace<D>::bounds() const {
  return halfSpaceBounds<D>(point_, normal_);
}

template <int D>
Aabb<D> HalfSpace<D>::placedBounds(const Similarity<D>& T) const {
  return halfSpaceBounds<D>(T.toWorld(point_), T.rotate(normal_));
}

template <int D>
Real HalfSpace<D>::volume() const {
  return kInf;
}

// --- surfaces for display ----------------------------------------------------------------

namespace {

/// Two unit vectors that make (u, v, a) an orthonormal basis.
void basisAround(const Vec<3>& a, Vec<3>& u, Vec<3>& v) {
  const Vec<3> t = std::abs(a[0]) < Real(0.9) ? Vec<3>(1, 0, 0) : Vec<3>(0, 1, 0);
  u = glm::normalize(glm::cross(a, t));
  v = glm::cross(a, u);
}

/// The point on the circle of `radius` about c in the plane (u, v) at angle 2 pi k / n.
Vec<3> onCircle(const Vec<3>& c, const Vec<3>& u, const Vec<3>& v, Real radius, int k, int n) {
  const double phi = 2 * M_PI * k / n;
  return c + radius * (static_cast<Real>(std::cos(phi)) * u + static_cast<Real>(std::sin(phi)) * v);
}

}  // namespace

template <int D>
SurfaceMesh<D> Box<D>::surface(const Similarity<D>& T, const Aabb<D>&) const {
  SurfaceMesh<D> m;
  // corner c: bit k set -> max along axis k
  for (std::uint32_t c = 0; c < (1u << D); ++c) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = (c >> k) & 1 ? max_[k] : min_[k];
    m.points.push_back(T.toWorld(x));
  }
  if constexpr (D == 2) {
    m.cells = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};
  } else {
    // two triangles per face, wound outwards
    m.cells = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  }
  return m;
}

template <int D>
SurfaceMesh<D> Sphere<D>::surface(const Similarity<D>& T, const Aabb<D>&) const {
  SurfaceMesh<D> m;
  const int n = kSurfaceSegments;
  if constexpr (D == 2) {
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * M_PI * k / n;
      m.points.push_back(T.toWorld(center_ + radius_ * Vec<2>(Real(std::cos(phi)), Real(std::sin(phi)))));
      m.cells.push_back({std::uint32_t(k), std::uint32_t((k + 1) % n)});
    }
  } else {
    // rings of latitude between the poles: n / 2 bands, n sectors
    const int rings = n / 2;
    m.points.push_back(T.toWorld(center_ - Vec<3>(0, 0, radius_)));
    for (int r = 1; r < rings; ++r) {
      const double theta = M_PI * r / rings;  // from the south pole
      const Real z = -radius_ * Real(std::cos(theta)), rho = radius_ * Real(std::sin(theta));
      for (int k = 0; k < n; ++k)
        m.points.push_back(T.toWorld(onCircle(center_ + Vec<3>(0, 0, z), {1, 0, 0}, {0, 1, 0}, rho, k, n)));
    }
    m.points.push_back(T.toWorld(center_ + Vec<3>(0, 0, radius_)));
    const auto at = [&](int r, int k) { return std::uint32_t(1 + (r - 1) * n + (k % n)); };
    const auto top = std::uint32_t(m.points.size() - 1);
    for (int k = 0; k < n; ++k) {
      m.cells.push_back({0, at(1, k + 1), at(1, k)});
      for (int r = 1; r + 1 < rings; ++r) {
        m.cells.push_back({at(r, k), at(r, k + 1), at(r + 1, k + 1)});
        m.cells.push_back({at(r, k), at(r + 1, k + 1), at(r + 1, k)});
      }
      m.cells.push_back({at(rings - 1, k), at(rings - 1, k + 1), top});
    }
  }
  return m;
}

SurfaceMesh<3> Cylinder::surface(const Similarity<3>& T, const Aabb<3>&) const {
  SurfaceMesh<3> m;
  const int n = kSurfaceSegments;
  Vec<3> u, v;
  basisAround(axis_, u, v);
  const Vec<3> lo = center_ - halfHeight_ * axis_, hi = center_ + halfHeight_ * axis_;
  for (int k = 0; k < n; ++k) m.points.push_back(T.toWorld(onCircle(lo, u, v, radius_, k, n)));
  for (int k = 0; k < n; ++k) m.points.push_back(T.toWorld(onCircle(hi, u, v, radius_, k, n)));
  m.points.push_back(T.toWorld(lo));
  m.points.push_back(T.toWorld(hi));
  const auto N = std::uint32_t(n), cLo = 2 * N, cHi = 2 * N + 1;
  for (std::uint32_t k = 0; k < N; ++k) {
    const std::uint32_t k1 = (k + 1) % N;
    m.cells.push_back({k, k1, N + k1});
    m.cells.push_back({k, N + k1, N + k});
    m.cells.push_back({cLo, k1, k});
    m.cells.push_back({cHi, N + k, N + k1});
  }
  return m;
}

template <int D>
SurfaceMesh<D> HalfSpace<D>::surface(const Similarity<D>& T, const Aabb<D>& clip) const {
  SurfaceMesh<D> m;
  if (!clip.bounded()) return m;
  const Vec<D> p = T.toWorld(point_), n = T.rotate(normal_);
  // where the plane (x - p).n = 0 crosses the clip box's edges
  std::vector<Vec<D>> hits;
  for (std::uint32_t c = 0; c < (1u << D); ++c)
    for (int k = 0; k < D; ++k) {
      if ((c >> k) & 1) continue;  // each edge once, from its lower corner along axis k
      Vec<D> a;
      for (int j = 0; j < D; ++j) a[j] = (c >> j) & 1 ? clip.max[j] : clip.min[j];
      Vec<D> b = a;
      b[k] = clip.max[k];
      const Real da = dot<D>(a - p, n), db = dot<D>(b - p, n);
      if (!((da <= 0 && db >= 0) || (da >= 0 && db <= 0))) continue;
      if (da == db) continue;  // the edge lies in the plane: its corners end other edges
      const Vec<D> h = a + (da / (da - db)) * (b - a);
      // a plane through a corner meets several edges there: once
      const Real tol = Real(1e-6) * glm::length(clip.max - clip.min);
      if (std::none_of(hits.begin(), hits.end(), [&](const Vec<D>& q) { return glm::length(q - h) <= tol; }))
        hits.push_back(h);
    }
  // the crossing polygon, its corners in order around their centroid
  if (hits.size() < static_cast<std::size_t>(D)) return m;
  Vec<D> c(0);
  for (const auto& h : hits) c += h;
  c /= static_cast<Real>(hits.size());
  if constexpr (D == 2) {
    // the two extreme crossings along the line
    const Vec<2> t(-n[1], n[0]);
    auto lo = hits[0], hi = hits[0];
    for (const auto& h : hits) {
      if (dot<2>(h - c, t) < dot<2>(lo - c, t)) lo = h;
      if (dot<2>(h - c, t) > dot<2>(hi - c, t)) hi = h;
    }
    m.points = {lo, hi};
    m.cells = {{0, 1}};
  } else {
    Vec<3> u, v;
    basisAround(n, u, v);
    std::sort(hits.begin(), hits.end(), [&](const Vec<3>& a, const Vec<3>& b) {
      return std::atan2(dot<3>(a - c, v), dot<3>(a - c, u)) < std::atan2(dot<3>(b - c, v), dot<3>(b - c, u));
    });
    m.points.push_back(c);
    for (const auto& h : hits) m.points.push_back(h);
    const auto k = std::uint32_t(hits.size());
    for (std::uint32_t i = 0; i < k; ++i) m.cells.push_back({0, 1 + i, 1 + (i + 1) % k});
  }
  return m;
}

template class Box<2>;
template class Box<3>;
template class Sphere<2>;
template class Sphere<3>;
template class HalfSpace<2>;
template class HalfSpace<3>;

}  // namespace sph
