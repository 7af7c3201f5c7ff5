#include "cohort/dynamics/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace cohort {
namespace {

BodyState single_integrator(double u_max, const BodyState& body, const Vec3& u, double dt) {
  // (1): p' = u, |u| <= u_max
  const Vec3 v = clamp_norm(u, u_max);
  return {body.position + v * dt, v, body.heading};
}

BodyState double_integrator(const DynamicsSpec& d, double u_max, const BodyState& body,
                            const Vec3& u, double dt) {
  // Velocity-tracking inner loop: the controller's u is the velocity the body should have.
  const Vec3 a = clamp_norm((u - body.velocity) * d.velocity_gain, d.accel_max);
  const Vec3 v = clamp_norm(body.velocity + a * dt, u_max);
  return {body.position + v * dt, v, body.heading};
}

BodyState unicycle(const DynamicsSpec& d, double u_max, const BodyState& body, const Vec3& u,
                   double dt) {
  // Input-output feedback linearisation of the point l ahead of the axle:
  // p = axle + l [cos t, sin t], p' = R(t) [v, l w] = u  =>  [v, w] = [u.e_t, u.n_t / l].
  const double c = std::cos(body.heading);
  const double s = std::sin(body.heading);
  const double l = d.lookahead;
  const double forward = std::clamp(c * u.x + s * u.y, -u_max, u_max);
  const double omega = std::clamp((-s * u.x + c * u.y) / l, -d.omega_max, d.omega_max);
  const Vec3 axle = body.position - Vec3{l * c, l * s, 0.0};
  const Vec3 axle_next = axle + Vec3{forward * c, forward * s, 0.0} * dt;
  const double heading = body.heading + omega * dt;
  const Vec3 p = axle_next + Vec3{l * std::cos(heading), l * std::sin(heading), 0.0};
  return {p, (p - body.position) / dt, heading};
}

}  // namespace

BodyState integrate(const DynamicsSpec& dynamics, double u_max, bool planar, const BodyState& body,
                    const Vec3& u, double dt) {
  const Vec3 command = planar ? Vec3{u.x, u.y, 0.0} : u;
  BodyState next;
  switch (dynamics.type) {
    case DynamicsType::kSingleIntegrator:
      next = single_integrator(u_max, body, command, dt);
      break;
    case DynamicsType::kDoubleIntegrator:
      next = double_integrator(dynamics, u_max, body, command, dt);
      break;
    case DynamicsType::kUnicycle:
      next = unicycle(dynamics, u_max, body, command, dt);
      break;
  }
  if (planar) {
    next.position.z = body.position.z;
    next.velocity.z = 0.0;
  }
  return next;
}

}  // namespace cohort
