#include "cohort/safety/qp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cohort {
namespace {

constexpr double kTolerance = 1e-10;  // relative slack of the feasibility and multiplier tests

// A candidate active set: up to three constraint indices, and whether the speed bound is active.
struct ActiveSet {
  std::array<int, 3> index{};
  int size = 0;
  bool ball = false;
};

// Solves G x = r for the Gram matrix G_ij = a_i . a_j of `size` <= 3 rows; false when the rows
// are (nearly) dependent, so the active set does not define a point or a line.
bool solve_gram(const std::array<Vec3, 3>& a, int size, const std::array<double, 3>& r,
                std::array<double, 3>& x) {
  if (size == 0) return true;
  const double g00 = dot(a[0], a[0]);
  if (size == 1) {
    if (!(g00 > 1e-24)) return false;
    x[0] = r[0] / g00;
    return true;
  }
  const double g11 = dot(a[1], a[1]), g01 = dot(a[0], a[1]);
  if (size == 2) {
    const double det = g00 * g11 - g01 * g01;
    if (!(det > 1e-12 * g00 * g11)) return false;
    x[0] = (g11 * r[0] - g01 * r[1]) / det;
    x[1] = (g00 * r[1] - g01 * r[0]) / det;
    return true;
  }
  const double g22 = dot(a[2], a[2]), g02 = dot(a[0], a[2]), g12 = dot(a[1], a[2]);
  // Cofactors of the symmetric 3x3 Gram matrix.
  const double c00 = g11 * g22 - g12 * g12, c01 = g02 * g12 - g01 * g22,
               c02 = g01 * g12 - g02 * g11, c11 = g00 * g22 - g02 * g02,
               c12 = g01 * g02 - g00 * g12, c22 = g00 * g11 - g01 * g01;
  const double det = g00 * c00 + g01 * c01 + g02 * c02;
  if (!(det > 1e-12 * g00 * g11 * g22)) return false;
  x[0] = (c00 * r[0] + c01 * r[1] + c02 * r[2]) / det;
  x[1] = (c01 * r[0] + c11 * r[1] + c12 * r[2]) / det;
  x[2] = (c02 * r[0] + c12 * r[1] + c22 * r[2]) / det;
  return true;
}

struct Candidate {
  Vec3 u;
  bool valid = false;       // the active set defines a point of its kind
  bool multipliers = true;  // every multiplier >= 0 (the KKT sign conditions)
};

// The point that minimises |u - u_nom| with the constraints of `set` held as equalities (and
// |u| = u_max when set.ball), and the signs of its multipliers.
Candidate candidate(const Vec3& u_nom, std::span<const HalfSpace> h, double u_max,
                    const ActiveSet& set) {
  Candidate c;
  std::array<Vec3, 3> a{};
  std::array<double, 3> b{};
  for (int k = 0; k < set.size; ++k) {
    a[static_cast<std::size_t>(k)] =
        h[static_cast<std::size_t>(set.index[static_cast<std::size_t>(k)])].a;
    b[static_cast<std::size_t>(k)] =
        h[static_cast<std::size_t>(set.index[static_cast<std::size_t>(k)])].b;
  }
  const auto back = [&](const std::array<double, 3>& x) {  // A^T x
    Vec3 v;
    for (int k = 0; k < set.size; ++k)
      v += a[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
    return v;
  };
  std::array<double, 3> r{}, x{};
  // One step of iterative refinement of A v = b: with two nearly opposite normals (a body on each
  // side, both conditions at b = 0 as the delay margin writes them) the Gram matrix is
  // ill-conditioned and the first solve misses by more than the feasibility test's slack.
  const auto refine = [&](Vec3& v, std::array<double, 3>& coefficients) {
    std::array<double, 3> residual{}, correction{};
    for (int k = 0; k < set.size; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      residual[uk] = b[uk] - dot(a[uk], v);
    }
    if (!solve_gram(a, set.size, residual, correction)) return;
    v += back(correction);
    for (int k = 0; k < set.size; ++k) {
      coefficients[static_cast<std::size_t>(k)] += correction[static_cast<std::size_t>(k)];
    }
  };
  if (!set.ball) {
    // u = u_nom + A^T lambda with A u = b.
    for (int k = 0; k < set.size; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      r[uk] = b[uk] - dot(a[uk], u_nom);
    }
    if (!solve_gram(a, set.size, r, x)) return c;
    c.u = u_nom + back(x);
    refine(c.u, x);
    c.valid = true;
    for (int k = 0; k < set.size; ++k) {
      c.multipliers = c.multipliers && x[static_cast<std::size_t>(k)] >= -kTolerance;
    }
    return c;
  }
  // On the sphere: the affine set's point nearest the origin, plus the part of u_nom in the
  // set's directions scaled onto the sphere; (1 + nu) u = u_nom + A^T lambda with nu >= 0.
  if (!solve_gram(a, set.size, b, x)) return c;
  Vec3 centre = back(x);
  refine(centre, x);
  for (int k = 0; k < set.size; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    r[uk] = dot(a[uk], u_nom);
  }
  std::array<double, 3> y{};
  solve_gram(a, set.size, r, y);
  const Vec3 free = u_nom - back(y);  // u_nom projected onto the null space of A
  const double free_norm = norm(free);
  const double rho_sq = u_max * u_max - norm_squared(centre);
  if (!(rho_sq > 0.0) || !(free_norm > 1e-15 * (1.0 + norm(u_nom)))) return c;
  const double rho = std::sqrt(rho_sq);
  c.u = centre + free * (rho / free_norm);
  c.valid = true;
  const double scale = free_norm / rho;  // 1 + nu
  c.multipliers = scale >= 1.0 - kTolerance;
  for (int k = 0; k < set.size; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    r[uk] = dot(a[uk], c.u * scale - u_nom);
  }
  solve_gram(a, set.size, r, x);
  for (int k = 0; k < set.size; ++k) {
    c.multipliers = c.multipliers && x[static_cast<std::size_t>(k)] >= -kTolerance;
  }
  return c;
}

bool satisfies(const Vec3& u, std::span<const HalfSpace> h, double u_max) {
  if (norm_squared(u) > u_max * u_max * (1.0 + kTolerance)) return false;
  for (const HalfSpace& c : h) {
    if (dot(c.a, u) < c.b - kTolerance * (1.0 + std::abs(c.b))) return false;
  }
  return true;
}

// The constraints that can be active inside the ball: a . u >= -u_max |a| holds for every
// |u| <= u_max, so b below that never binds. A zero normal with b > 0 can never hold.
struct Relevant {
  std::array<int, kMaxHalfSpaces> index{};
  int size = 0;
  bool impossible = false;
};

Relevant relevant_constraints(std::span<const HalfSpace> h, double u_max) {
  Relevant out;
  for (std::size_t k = 0; k < h.size() && k < kMaxHalfSpaces; ++k) {
    const double length = norm(h[k].a);
    if (!(length > 1e-12)) {
      out.impossible = out.impossible || h[k].b > kTolerance;
      continue;
    }
    if (h[k].b > -u_max * length)
      out.index[static_cast<std::size_t>(out.size++)] = static_cast<int>(k);
  }
  out.impossible = out.impossible || h.size() > kMaxHalfSpaces;
  return out;
}

// Visits every active set of up to three relevant constraints, without then with the ball (at
// most two constraints with it), in growing size; stops when `visit` returns true.
template <class Visit>
void for_each_active_set(const Relevant& rel, Visit&& visit) {
  const int m = rel.size;
  const auto id = [&](int k) { return rel.index[static_cast<std::size_t>(k)]; };
  for (int ball = 0; ball < 2; ++ball) {
    if (visit(ActiveSet{{}, 0, ball == 1})) return;
  }
  for (int i = 0; i < m; ++i) {
    for (int ball = 0; ball < 2; ++ball) {
      if (visit(ActiveSet{{id(i), 0, 0}, 1, ball == 1})) return;
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      for (int ball = 0; ball < 2; ++ball) {
        if (visit(ActiveSet{{id(i), id(j), 0}, 2, ball == 1})) return;
      }
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      for (int k = j + 1; k < m; ++k) {
        if (visit(ActiveSet{{id(i), id(j), id(k)}, 3, false})) return;
      }
    }
  }
}

}  // namespace

Projection project_command(const Vec3& u_nom, std::span<const HalfSpace> constraints,
                           double u_max) {
  if (satisfies(u_nom, constraints, u_max)) return {u_nom, true, false};
  const Relevant rel = relevant_constraints(constraints, u_max);
  Projection out{u_nom, false, true};
  if (rel.impossible) return out;
  for_each_active_set(rel, [&](const ActiveSet& set) {
    const Candidate c = candidate(u_nom, constraints, u_max, set);
    if (!c.valid || !c.multipliers || !satisfies(c.u, constraints, u_max)) return false;
    out.u = clamp_norm(c.u, u_max);
    out.feasible = true;
    return true;
  });
  return out;
}

Projection project_command_exhaustive(const Vec3& u_nom, std::span<const HalfSpace> constraints,
                                      double u_max) {
  if (satisfies(u_nom, constraints, u_max)) return {u_nom, true, false};
  const Relevant rel = relevant_constraints(constraints, u_max);
  Projection out{u_nom, false, true};
  if (rel.impossible) return out;
  double best = std::numeric_limits<double>::infinity();
  for_each_active_set(rel, [&](const ActiveSet& set) {
    const Candidate c = candidate(u_nom, constraints, u_max, set);
    if (c.valid && satisfies(c.u, constraints, u_max) && norm_squared(c.u - u_nom) < best) {
      best = norm_squared(c.u - u_nom);
      out.u = clamp_norm(c.u, u_max);
      out.feasible = true;
    }
    return false;
  });
  return out;
}

Projection relax_command(const Vec3& u_nom, std::span<const HalfSpace> constraints, double u_max) {
  const std::size_t n = std::min(constraints.size(), kMaxHalfSpaces);
  // At t = max_k (b_k + |a_k| u_max) every |u| <= u_max meets every relaxed condition.
  double hi = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    hi = std::max(hi, constraints[k].b + norm(constraints[k].a) * u_max);
  std::array<HalfSpace, kMaxHalfSpaces> relaxed;
  const auto at = [&](double t) {
    for (std::size_t k = 0; k < n; ++k) relaxed[k] = {constraints[k].a, constraints[k].b - t};
    return project_command(u_nom, std::span(relaxed.data(), n), u_max);
  };
  Projection best = at(hi);
  double lo = 0.0;  // the caller found t = 0 infeasible
  for (int i = 0; i < 100 && hi - lo > 1e-12 * (1.0 + hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    const Projection p = at(mid);
    if (p.feasible) {
      hi = mid;
      best = p;
    } else {
      lo = mid;
    }
  }
  best.feasible = false;
  best.changed = true;
  best.shortfall = hi;
  return best;
}

}  // namespace cohort
