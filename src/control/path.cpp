#include "cohort/control/path.hpp"

#include <cmath>
#include <numbers>

namespace cohort {
namespace {

Vec3 along_waypoints(const PathSpec& path, const Vec3& origin, double t) {
  // Walk the polyline origin -> w_1 -> ... -> w_n (-> w_1 when looping) at constant speed.
  double remaining = path.speed * t;
  Vec3 from = origin;
  const std::size_t n = path.waypoints.size();
  if (path.loop && n >= 2) {
    // After reaching w_1 the motion is periodic over the closed polygon w_1 .. w_n, w_1.
    const double lead_in = norm(path.waypoints[0] - origin);
    if (remaining > lead_in) {
      remaining -= lead_in;
      double perimeter = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        perimeter += norm(path.waypoints[(k + 1) % n] - path.waypoints[k]);
      }
      if (perimeter > 0.0) remaining = std::fmod(remaining, perimeter);
      for (std::size_t k = 0;; k = (k + 1) % n) {
        const Vec3& a = path.waypoints[k];
        const Vec3& b = path.waypoints[(k + 1) % n];
        const double len = norm(b - a);
        if (remaining <= len || perimeter <= 0.0) {
          return len > 0.0 ? a + (b - a) * (remaining / len) : a;
        }
        remaining -= len;
      }
    }
  }
  for (const Vec3& to : path.waypoints) {
    const double len = norm(to - from);
    if (remaining <= len) return len > 0.0 ? from + (to - from) * (remaining / len) : to;
    remaining -= len;
    from = to;
  }
  return from;
}

}  // namespace

Vec3 path_position(const PathSpec& path, const Vec3& origin, double t) {
  switch (path.type) {
    case PathType::kStatic:
      return origin;
    case PathType::kSinusoid:
      // (18): p_T = [x0 + v t, y0 + A sin(2 pi f t)]
      return origin + Vec3{path.speed * t,
                           path.amplitude *
                               std::sin(2.0 * std::numbers::pi * path.frequency * t + path.phase),
                           0.0};
    case PathType::kWaypoints:
      return along_waypoints(path, origin, t);
    case PathType::kVelocity:
      return origin + path.velocity * t;
  }
  return origin;
}

double path_max_speed(const PathSpec& path) {
  switch (path.type) {
    case PathType::kStatic:
      return 0.0;
    case PathType::kSinusoid: {
      const double lateral = 2.0 * std::numbers::pi * path.frequency * path.amplitude;
      return std::sqrt(path.speed * path.speed + lateral * lateral);
    }
    case PathType::kWaypoints:
      return path.speed;
    case PathType::kVelocity:
      return norm(path.velocity);
  }
  return 0.0;
}

}  // namespace cohort
