#include "cohort/resilience/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cohort {
namespace {

// A ray stops when it is this close to a surface (m): far below any agent radius, far above the
// rounding in the distance functions.
constexpr double kHitTolerance = 1e-6;

// Sphere tracing converges in one step on a face met head-on and geometrically on oblique ones;
// a ray grazing a surface may crawl, and then the march stops early (see below).
constexpr int kMaxSteps = 256;

double nearest_surface(const Vec3& point, std::span<const ObstacleView> obstacles) {
  double d = std::numeric_limits<double>::infinity();
  for (const ObstacleView& o : obstacles) {
    d = std::min(d, surface_distance(*o.geometry, o.center, point).distance);
  }
  return d;
}

struct RayResult {
  double free = 0.0;
  bool hit = false;
};

// Marches from `start` along unit `dir`. Each step advances by the distance to the nearest
// surface, which cannot overshoot one. A start inside an obstacle (distance <= 0) is a hit at 0.
RayResult march(const Vec3& start, const Vec3& dir, double range,
                std::span<const ObstacleView> obstacles) {
  double t = 0.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const double d = nearest_surface(start + dir * t, obstacles);
    // `!(d > tol)` also stops on a NaN distance instead of carrying it into the reading.
    if (!(d > kHitTolerance)) return {std::min(t, range), true};
    t += d;
    if (t >= range) return {range, false};
  }
  // Out of steps (a ray grazing a surface): the distance covered so far is free, and the rest is
  // unknown, so report it as a hit; an under-estimate only makes the formation shrink more.
  return {std::min(t, range), true};
}

}  // namespace

// Look-ahead for formation scaling (report (10)-(11), Fig 18; SPEC "Resilience"): the leader
// measures the free width beside its path instead of being given the scale factors.
CorridorReading measure_corridor(const Vec3& from, const Vec3& heading, double ahead, double range,
                                 int stations, std::span<const ObstacleView> obstacles) {
  if (stations < 1) throw std::invalid_argument("measure_corridor: stations must be >= 1");
  if (!is_finite(from) || !std::isfinite(ahead) || !(ahead >= 0.0) || !std::isfinite(range) ||
      !(range >= 0.0)) {
    throw std::invalid_argument("measure_corridor: from, ahead >= 0 and range >= 0 must be finite");
  }
  const double planar = std::hypot(heading.x, heading.y);
  if (!(planar > 0.0) || !std::isfinite(planar)) {
    throw std::invalid_argument("measure_corridor: heading must be finite and nonzero in x-y");
  }
  for (const ObstacleView& o : obstacles) {
    if (o.geometry == nullptr) throw std::invalid_argument("measure_corridor: null obstacle");
  }

  // Rays stay in the horizontal plane through `from`; left is the heading turned by +90 deg.
  const Vec3 forward{heading.x / planar, heading.y / planar, 0.0};
  const Vec3 left{-forward.y, forward.x, 0.0};
  const Vec3 right{forward.y, -forward.x, 0.0};

  CorridorReading reading{range, range, false};
  for (int k = 0; k < stations; ++k) {
    // k * ahead / (stations - 1) puts the last station exactly at `ahead`.
    const double along = stations == 1 ? 0.0 : ahead * k / (stations - 1);
    const Vec3 station = from + forward * along;
    const RayResult l = march(station, left, range, obstacles);
    const RayResult r = march(station, right, range, obstacles);
    reading.left = std::min(reading.left, l.free);
    reading.right = std::min(reading.right, r.free);
    reading.constrained = reading.constrained || l.hit || r.hit;
  }
  return reading;
}

}  // namespace cohort
