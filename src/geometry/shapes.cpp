#include "cohort/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace cohort {
namespace {

// Direction used wherever the gradient is not unique (sphere center, cylinder axis). Horizontal so
// that a planar agent sitting on the degenerate set still gets pushed within its plane.
constexpr Vec3 kDefaultNormal{1.0, 0.0, 0.0};

// sgn with sgn(0) = +1, so ties on a medial plane resolve to the positive side deterministically.
double side(double v) { return v < 0.0 ? -1.0 : 1.0; }

// Unit vector along `v` and |v|; scales by the largest component first so tiny (even subnormal)
// offsets still normalise exactly instead of underflowing to 0/0.
Vec3 unit_or_default(const Vec3& v, double& length) {
  // Fast path: a length well inside the normal range needs no rescaling.
  const double n2 = norm_squared(v);
  if (n2 > 1e-280 && n2 < 1e280) {
    length = std::sqrt(n2);
    return v * (1.0 / length);
  }
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0.0) || !std::isfinite(m)) {
    length = (m > 0.0) ? m : 0.0;
    return kDefaultNormal;
  }
  const Vec3 s = v / m;
  const double n = norm(s);
  length = m * n;
  return s / n;
}

SurfacePoint sphere_distance(double radius, const Vec3& q) {
  double len = 0.0;
  const Vec3 n = unit_or_default(q, len);
  return {len - radius, n};
}

SurfacePoint cylinder_distance(double radius, double half_height, const Vec3& q) {
  double rho = 0.0;
  const Vec3 radial = unit_or_default(Vec3{q.x, q.y, 0.0}, rho);
  const double dr = rho - radius;
  if (half_height <= 0.0) return {dr, radial};  // unbounded in z

  const double dz = std::abs(q.z) - half_height;
  const Vec3 axial{0.0, 0.0, side(q.z)};
  if (dr > 0.0 && dz > 0.0) {
    // Beyond the rim: the nearest surface point is on the circular edge.
    const double d = std::hypot(dr, dz);
    const Vec3 n = radial * (dr / d) + axial * (dz / d);
    return {d, n / norm(n)};
  }
  // Outside through the mantle or a cap, or inside: the nearer of the two surfaces. Ties (on the
  // inner medial cone) pick the mantle.
  if (dr >= dz) return {dr, radial};
  return {dz, axial};
}

SurfacePoint box_distance(const ObstacleGeometry& g, const Vec3& q) {
  // World -> box frame: rotate by -yaw about z.
  const double c = g.cos_yaw;
  const double s = g.sin_yaw;
  const Vec3 local{c * q.x + s * q.y, -s * q.x + c * q.y, q.z};
  const double a[3] = {std::abs(local.x) - g.half_extents.x, std::abs(local.y) - g.half_extents.y,
                       std::abs(local.z) - g.half_extents.z};
  const double sg[3] = {side(local.x), side(local.y), side(local.z)};

  Vec3 n_local;
  double d = 0.0;
  if (a[0] > 0.0 || a[1] > 0.0 || a[2] > 0.0) {
    // Outside: distance to the nearest point of the box, the positive parts of the excess.
    const Vec3 excess{std::max(a[0], 0.0) * sg[0], std::max(a[1], 0.0) * sg[1],
                      std::max(a[2], 0.0) * sg[2]};
    n_local = unit_or_default(excess, d);
  } else {
    // Inside: the nearest face; the lowest axis wins a tie.
    int k = 0;
    if (a[1] > a[k]) k = 1;
    if (a[2] > a[k]) k = 2;
    d = a[k];
    double e[3] = {0.0, 0.0, 0.0};
    e[k] = sg[k];
    n_local = Vec3{e[0], e[1], e[2]};
  }
  // Box frame -> world.
  Vec3 n{c * n_local.x - s * n_local.y, s * n_local.x + c * n_local.y, n_local.z};
  n = n / norm(n);  // cos^2 + sin^2 may differ from 1 by rounding
  return {d, n};
}

}  // namespace

ObstacleGeometry make_geometry(const ObstacleSpec& spec) {
  ObstacleGeometry g;
  g.shape = spec.shape;
  switch (spec.shape) {
    case ObstacleShape::kSphere:
      g.radius = spec.radius;
      break;
    case ObstacleShape::kCylinder:
      g.radius = spec.radius;
      g.half_height = spec.height > 0.0 ? 0.5 * spec.height : 0.0;
      break;
    case ObstacleShape::kBox:
      g.half_extents = spec.half_extents;
      g.cos_yaw = std::cos(spec.yaw);
      g.sin_yaw = std::sin(spec.yaw);
      break;
  }
  return g;
}

SurfacePoint surface_distance(const ObstacleGeometry& geometry, const Vec3& center,
                              const Vec3& point) {
  const Vec3 q = point - center;
  switch (geometry.shape) {
    case ObstacleShape::kSphere:
      return sphere_distance(geometry.radius, q);
    case ObstacleShape::kCylinder:
      return cylinder_distance(geometry.radius, geometry.half_height, q);
    case ObstacleShape::kBox:
      return box_distance(geometry, q);
  }
  return sphere_distance(geometry.radius, q);
}

}  // namespace cohort
