#include "cohort/model.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "cohort/avoidance/apf.hpp"
#include "cohort/control/path.hpp"
#include "cohort/safety/barrier.hpp"
#include "cohort/spatial/point_grid.hpp"
#include "cohort/state.hpp"
#include "mission/plan.hpp"

namespace cohort {

std::string IdColumn::operator[](std::size_t i) const {
  if (i < own_.size()) return own_[i];
  const std::size_t j = i - own_.size();
  const auto per = static_cast<std::size_t>(per_swarm_);
  const auto r = static_cast<int>(j % per);
  std::string id;
  id.reserve(24);
  id.push_back('s');
  id.append(std::to_string(j / per));
  id.push_back('.');
  if (r == 0) {
    id.push_back('T');
  } else if (r <= leaders_) {
    id.push_back('L');
    id.append(std::to_string(r - 1));
  } else {
    id.push_back('F');
    id.append(std::to_string(r - 1 - leaders_));
  }
  return id;
}

std::vector<std::string> IdColumn::to_vector() const {
  std::vector<std::string> out;
  out.reserve(count_);
  for (std::size_t i = 0; i < count_; ++i) out.push_back((*this)[i]);
  return out;
}

int IdColumn::find(const std::string& id) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if ((*this)[i] == id) return static_cast<int>(i);
  }
  return -1;
}
namespace {

// The profile of a body: profiles[0]'s gains and field with this body's bounds. Agents whose
// bodies are alike share one entry (an agent with a registered law gets one of its own, which
// carries its binding), so a field of a million agents keeps two.
class BodyProfiles {
 public:
  explicit BodyProfiles(std::deque<ControlProfile>& profiles) : profiles_(profiles) {}

  const ControlProfile* get(double u_max, double radius, double sensor_range,
                            const DynamicsSpec* dynamics, const LawBinding* law = nullptr) {
    const DynamicsSpec d = dynamics != nullptr ? *dynamics : DynamicsSpec{};
    const Key key{u_max,
                  radius,
                  sensor_range,
                  dynamics != nullptr ? 1.0 : 0.0,
                  static_cast<double>(d.type),
                  d.accel_max,
                  d.velocity_gain,
                  d.lookahead,
                  d.omega_max};
    // A NaN (a spec built in code, past the loader's ranges) compares equal to every key: such a
    // body gets a profile of its own rather than another's.
    const bool comparable =
        std::none_of(key.begin(), key.end(), [](double x) { return std::isnan(x); });
    if (law == nullptr && comparable) {
      if (const auto it = seen_.find(key); it != seen_.end()) return it->second;
    }
    ControlProfile p = profiles_.front();
    p.u_max = u_max;
    p.radius = radius;
    p.sensor_range = sensor_range;
    p.dynamics = dynamics;
    p.law = law;
    profiles_.push_back(p);  // a deque: the entries already handed out stay where they are
    if (law == nullptr && comparable) seen_.emplace(key, &profiles_.back());
    return &profiles_.back();
  }

 private:
  using Key = std::array<double, 9>;  // the body's values, compared in order
  std::deque<ControlProfile>& profiles_;
  std::map<Key, const ControlProfile*> seen_;
};

// A registered law and its parameters for agent `a` (control/law.hpp); the loader checked them
// already, a spec built in code is checked here.
const LawBinding& bind_registered_law(const AgentSpec& a, std::deque<LawBinding>& out) {
  SourceLocation where = a.where;
  where.key += ".control";
  const Law* law = law_registry().find(a.law.name);
  if (law == nullptr || law->builtin != ControlLaw::kCustom) {
    throw ScenarioError(where, "no control law '" + a.law.name + "' is registered");
  }
  LawBinding b;
  const LawParamCheck check = bind_law(*law, a.law.params, a.law.values, b);
  if (check.unknown >= 0) {
    throw ScenarioError(where, "control law '" + law->name + "' has no parameter '" +
                                   a.law.params[static_cast<std::size_t>(check.unknown)] + "'");
  }
  if (check.out_of_range >= 0) {
    throw ScenarioError(where, "parameter '" +
                                   a.law.params[static_cast<std::size_t>(check.out_of_range)] +
                                   "' of control law '" + law->name + "' is out of its range");
  }
  out.push_back(b);
  return out.back();
}

bool is_reference_law(ControlLaw law) {
  return law == ControlLaw::kPath || law == ControlLaw::kGoal || law == ControlLaw::kNone ||
         law == ControlLaw::kMission;
}

std::string join_ids(const IdColumn& ids, const std::vector<int>& which) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(which.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) {
    if (!out.empty()) out.append(", ");
    out.append(ids[static_cast<std::size_t>(which[k])]);
  }
  if (which.size() > shown) out.append(" and " + std::to_string(which.size() - shown) + " more");
  return out;
}

// Breadth-first search over in-neighbours from one start, with a visit stamp per node so that
// repeated searches cost only what they visit (no O(N) reset per search).
class UpstreamSearch {
 public:
  explicit UpstreamSearch(int nodes) : stamp_(static_cast<std::size_t>(nodes), 0) {}

  // Visits the nodes upstream of `start`: calls classify(j), which returns true to expand j
  // (continue through it) and false to stop there. Nodes are visited once, nearest first, lowest
  // index first at equal depth.
  template <class Classify>
  void run(const Digraph& g, int start, Classify&& classify) {
    ++current_;
    queue_.clear();
    queue_.push_back(start);
    stamp_[static_cast<std::size_t>(start)] = current_;
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for (int j : g.in_neighbours(queue_[head])) {
        const auto uj = static_cast<std::size_t>(j);
        if (stamp_[uj] == current_) continue;
        stamp_[uj] = current_;
        if (classify(j)) queue_.push_back(j);
      }
    }
  }

 private:
  std::vector<std::uint32_t> stamp_;
  std::vector<int> queue_;
  std::uint32_t current_ = 0;
};

// Leaders reaching each containment follower through followers; targets do not count (16).
void upstream_leaders(const Model& m, const Digraph& g, std::vector<int>& offsets,
                      std::vector<int>& leaders) {
  offsets.assign(static_cast<std::size_t>(m.agent_count) + 1, 0);
  leaders.clear();
  UpstreamSearch search(m.agent_count);
  for (int f = 0; f < m.agent_count; ++f) {
    const auto uf = static_cast<std::size_t>(f);
    offsets[uf] = static_cast<int>(leaders.size());
    if (m.agents[uf].control != ControlLaw::kContainment) continue;
    const std::size_t first = leaders.size();
    search.run(g, f, [&](int j) {
      const AgentParams& a = m.agents[static_cast<std::size_t>(j)];
      if (a.role == Role::kTarget) return false;
      if (a.control == ControlLaw::kContainment) return true;
      leaders.push_back(j);
      return false;
    });
    std::sort(leaders.begin() + static_cast<std::ptrdiff_t>(first), leaders.end());
  }
  offsets[static_cast<std::size_t>(m.agent_count)] = static_cast<int>(leaders.size());
}

void check_assumptions(Model& m, const Digraph& g) {
  const auto allowed = [&](const std::string& name) {
    const auto& allow = m.spec.graph.allow;
    return std::find(allow.begin(), allow.end(), name) != allow.end();
  };
  std::vector<int> formation, containment, roots;
  for (const AgentParams& a : m.agents) {
    if (a.control == ControlLaw::kFormation) formation.push_back(a.index);
    if (a.control == ControlLaw::kContainment) containment.push_back(a.index);
    if (is_reference_law(a.control)) roots.push_back(a.index);
  }

  // Assumption 2: information from a reference reaches every formation agent, through agents
  // whose messages enter (7)/(15) (containment followers' do not).
  AssumptionCheck tree{"spanning_tree",
                       "Assumption 2: a directed spanning tree rooted at the leader or virtual "
                       "target reaches every formation agent",
                       !formation.empty(),
                       true,
                       false,
                       "",
                       {}};
  {
    std::vector<bool> reached(static_cast<std::size_t>(m.agent_count), false);
    // Forward reachability from the roots over edges whose sender is not a containment agent.
    std::vector<std::vector<int>> out(static_cast<std::size_t>(m.agent_count));
    for (int i = 0; i < g.nodes; ++i) {
      for (int j : g.in_neighbours(i)) {
        if (m.agents[static_cast<std::size_t>(j)].control != ControlLaw::kContainment) {
          out[static_cast<std::size_t>(j)].push_back(i);
        }
      }
    }
    std::vector<int> queue(roots);
    for (int r : roots) reached[static_cast<std::size_t>(r)] = true;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      for (int i : out[static_cast<std::size_t>(queue[head])]) {
        if (!reached[static_cast<std::size_t>(i)]) {
          reached[static_cast<std::size_t>(i)] = true;
          queue.push_back(i);
        }
      }
    }
    for (int i : formation) {
      if (!reached[static_cast<std::size_t>(i)]) tree.offenders.push_back(i);
    }
    tree.holds = tree.offenders.empty();
    tree.detail =
        tree.holds
            ? std::to_string(formation.size()) + " formation agents reached from a leader or target"
            : "no path from a leader or target to " + join_ids(m.ids, tree.offenders);
  }

  // Assumption 4 (as SPEC reads it): a leader reaches every containment follower; Assumption 3:
  // at least two leaders span each follower's hull.
  AssumptionCheck reach{"leader_reachable",
                        "Assumption 4: every follower receives, directly or through other "
                        "followers, the state of at least one leader",
                        !containment.empty(),
                        true,
                        false,
                        "",
                        {}};
  AssumptionCheck hull{"hull",
                       "Assumption 3: at least two leaders span each follower's hull",
                       !containment.empty(),
                       true,
                       false,
                       "",
                       {}};
  {
    std::vector<int> offsets, leaders;
    upstream_leaders(m, g, offsets, leaders);
    for (int f : containment) {
      const int count =
          offsets[static_cast<std::size_t>(f) + 1] - offsets[static_cast<std::size_t>(f)];
      if (count == 0) reach.offenders.push_back(f);
      if (count < 2) hull.offenders.push_back(f);
    }
    reach.holds = reach.offenders.empty();
    reach.detail = reach.holds ? std::to_string(containment.size()) + " followers reach a leader"
                               : "no leader reaches " + join_ids(m.ids, reach.offenders);
    hull.holds = hull.offenders.empty();
    hull.detail = hull.holds ? "every follower hears two or more leaders"
                             : "fewer than two leaders reach " + join_ids(m.ids, hull.offenders);
  }

  for (AssumptionCheck* c : {&tree, &reach, &hull}) {
    c->allowed = allowed(c->name);
    if (!c->applies) c->detail = "no agent it applies to";
    m.assumptions.push_back(*c);
  }
  for (const AssumptionCheck& c : m.assumptions) {
    if (c.applies && !c.holds && !c.allowed) {
      // Point at the first agent that breaks it: that is where a `hears` link is missing.
      SourceLocation where = m.where(c.offenders.front());
      where.key += ".hears";
      throw ScenarioError(where, c.statement + " fails: " + c.detail +
                                     ". Add `hears` links, or list '" + c.name +
                                     "' in graph.allow if this is intended");
    }
  }
}

void compute_references(Model& m, const Digraph& g) {
  // Formation references p_k of (2): explicit, else the nearest upstream reference through
  // formation agents.
  std::map<std::string, int> index;
  for (int i = 0; i < m.listed_count; ++i) index.emplace(m.ids[static_cast<std::size_t>(i)], i);
  m.reference.assign(static_cast<std::size_t>(m.agent_count), -1);
  UpstreamSearch search(m.agent_count);
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (m.agents[ui].control != ControlLaw::kFormation) continue;
    if (i < m.listed_count && !m.spec.agents[ui].reference.empty()) {
      const AgentSpec& a = m.spec.agents[ui];
      const auto it = index.find(a.reference);
      if (it == index.end()) {
        SourceLocation where = a.where;
        where.key += ".reference";
        throw ScenarioError(where, "'" + a.reference + "' is not an agent id");
      }
      m.reference[ui] = it->second;
      continue;
    }
    int found = -1;
    search.run(g, i, [&](int j) {
      if (found >= 0) return false;
      const ControlLaw law = m.agents[static_cast<std::size_t>(j)].control;
      if (is_reference_law(law)) {
        found = j;
        return false;
      }
      return law == ControlLaw::kFormation;
    });
    m.reference[ui] = found;
  }
}

// The cold data every generated agent shares (AgentColumn): set once the count is known.
constexpr double kGeneratedHeading = 0.0;        // rad
constexpr double kGeneratedGoalTolerance = 0.1;  // m
constexpr double kGeneratedCommRange = 0.0;      // m: fixed links only

// Appends one agent's cold data of its own; its AgentParams is pushed by the caller.
void add_cold(Model& m, std::string id, std::uint16_t kind) {
  m.ids.push_back(std::move(id));
  m.kind.push_back(kind);
}

// The swarms of `generate:` (spec.hpp GenerateSpec): appended after the listed agents.
void generate_swarms(Model& m, BodyProfiles& bodies, std::vector<std::pair<int, int>>& edges) {
  const GenerateSpec& gen = m.spec.generate;
  if (gen.swarms <= 0) return;
  KindSpec kind;
  std::uint16_t kind_index = 0;
  for (std::size_t k = 0; k < m.spec.kinds.size(); ++k) {
    if (m.spec.kinds[k].name == gen.kind) {
      kind = m.spec.kinds[k];
      kind_index = static_cast<std::uint16_t>(k + 1);
    }
  }
  const DynamicsSpec* dynamics = &m.dynamics.back();  // reserved for the generated agents
  const int per_swarm = 1 + gen.leaders + gen.followers;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(gen.swarms))));
  std::mt19937_64 rng(m.spec.seed ^ 0x5bd1e995ULL);
  const auto jitter = [&](double half) { return (2.0 * uniform01(rng) - 1.0) * half; };
  const double two_pi = 2.0 * std::numbers::pi;

  PathSpec sinusoid;
  sinusoid.type = PathType::kSinusoid;
  sinusoid.speed = gen.speed;
  sinusoid.amplitude = gen.amplitude;
  sinusoid.frequency = gen.frequency;
  const double target_speed = path_max_speed(sinusoid);
  const ControlProfile* body_profile =
      bodies.get(kind.u_max, kind.radius, kind.sensor_range, dynamics);
  const ControlProfile* target_profile =
      bodies.get(target_speed * 1.01 + 1e-9, 0.1, kind.sensor_range, nullptr);
  // A leader or follower of the generated kind.
  const auto body = [&](int index, Role role, ControlLaw law) {
    AgentParams p;
    p.index = index;
    p.role = role;
    p.control = law;
    p.senses_obstacles = kind.senses_obstacles;
    p.senses_agents = kind.senses_agents;
    p.planar = kind.planar;
    p.profile = body_profile;
    return p;
  };

  // Their ids are made from their place (IdColumn): swarm s's target, leaders, followers.
  m.ids.generate(gen.swarms, gen.leaders, gen.followers);
  for (int s = 0; s < gen.swarms; ++s) {
    const int column = s % side;
    const int row = s / side;  // lattice row: integer division on purpose
    const Vec3 center{column * gen.spacing, row * gen.spacing, 0.0};
    const std::string prefix = "s" + std::to_string(s) + ".";
    const int base = static_cast<int>(m.agents.size());

    // The virtual target (18): a sinusoid along +x with a phase of its own.
    sinusoid.phase = two_pi * uniform01(rng);
    m.motions.push_back(sinusoid);
    AgentParams t;
    t.index = base;
    t.role = Role::kTarget;
    t.control = ControlLaw::kPath;
    t.senses_obstacles = t.senses_agents = false;
    t.origin = center;
    t.motion = &m.motions.back();
    t.profile = target_profile;
    m.agents.push_back(t);
    m.kind.push_back(0);

    // Leaders on a regular polygon around the target, in a ring fed by the target at 0 and L/2.
    for (int k = 0; k < gen.leaders; ++k) {
      const double a = two_pi * k / gen.leaders;
      AgentParams l = body(base + 1 + k, Role::kLeader, ControlLaw::kFormation);
      l.offset = {gen.formation_radius * std::cos(a), gen.formation_radius * std::sin(a), 0.0};
      const Vec3 start = center + l.offset + Vec3{jitter(0.3), jitter(0.3), 0.0};
      l.origin = start;
      m.agents.push_back(l);
      m.kind.push_back(kind_index);
      if (k == 0 || k == gen.leaders / 2) edges.emplace_back(l.index, base);
      edges.emplace_back(l.index, base + 1 + (k + gen.leaders - 1) % gen.leaders);
    }

    // Followers on a small ring inside; each hears three consecutive leaders (whose centroid is
    // inside the polygon, away from its edges) and the previous follower.
    for (int k = 0; k < gen.followers; ++k) {
      const double a = two_pi * (k + 0.5) / std::max(1, gen.followers);
      AgentParams f = body(base + 1 + gen.leaders + k, Role::kFollower, ControlLaw::kContainment);
      const double ring = 0.5 * gen.formation_radius;
      const Vec3 start =
          center + Vec3{ring * std::cos(a) + jitter(0.1), ring * std::sin(a) + jitter(0.1), 0.0};
      f.origin = start;
      m.agents.push_back(f);
      m.kind.push_back(kind_index);
      for (int j = 0; j < std::min(3, gen.leaders); ++j) {
        edges.emplace_back(f.index, base + 1 + (k + j) % gen.leaders);
      }
      if (k > 0) edges.emplace_back(f.index, f.index - 1);
    }
    (void)per_swarm;

    // One cylinder per lattice cell, in the swarm's lane just ahead of its leading edge: the swarm
    // meets it within seconds and has to part around it (APF at work from the first steps).
    if (gen.obstacle_radius > 0.0) {
      ObstacleSpec o;
      o.shape = ObstacleShape::kCylinder;
      o.radius = gen.obstacle_radius;
      o.center = center + Vec3{gen.formation_radius + 1.5 + gen.obstacle_radius, jitter(1.0), 0.0};
      m.obstacle_geometry.push_back(make_geometry(o));
      m.obstacle_ids.push_back(prefix + "O");
      m.obstacle_start.push_back(o.center);
    }
  }
}

// One formation group per reference that formation agents hold slots around.
void build_groups(Model& m) {
  std::map<int, std::vector<int>> by_reference;
  for (int i = 0; i < m.agent_count; ++i) {
    const int ref = m.reference[static_cast<std::size_t>(i)];
    if (ref >= 0) by_reference[ref].push_back(i);
  }
  const ScenarioSpec& s = m.spec;
  const bool gossip = !s.faults.empty() || s.resilience.reconfigure || s.resilience.elect_leader;
  m.groups.reserve(by_reference.size());  // agents point into it: no reallocation after this
  for (auto& [ref, slot_holders] : by_reference) {
    FormationGroup g;
    g.members.reserve(slot_holders.size() + 1);  // exact sizes: one group per generated swarm
    g.original.reserve(slot_holders.size() + 1);
    g.members.push_back(ref);
    g.members.insert(g.members.end(), slot_holders.begin(), slot_holders.end());
    for (int k : g.members) {
      g.original.push_back(k == ref ? Vec3{} : m.agents[static_cast<std::size_t>(k)].offset);
    }
    for (const Vec3& h : g.original) g.radius = std::max(g.radius, norm(h));
    g.reference = &m.agents[static_cast<std::size_t>(ref)];
    // The redundancy set must hold a formation for every count of followers that can remain.
    const std::size_t holders = g.members.size() - 1;
    if (s.resilience.reconfigure && !s.resilience.formations.empty() &&
        s.resilience.formations.size() + 1 < holders) {
      throw ScenarioError(
          s.resilience.where,
          "the formation around '" + m.ids[static_cast<std::size_t>(ref)] + "' has " +
              std::to_string(holders) +
              " followers, so formations needs an entry for every count from 1 to " +
              std::to_string(holders - 1) + ", got " +
              std::to_string(s.resilience.formations.size()));
    }
    // Into the profile table, not into m.spec: a vector's elements stay put when the Model moves.
    g.resilience = &m.profiles.front().resilience;
    g.scaling = &m.profiles.front().scaling;
    g.heartbeats = gossip && g.members.size() <= 64;
    if (g.heartbeats) {
      m.heartbeat_width = std::max(m.heartbeat_width, static_cast<int>(g.members.size()));
    }
    m.groups.push_back(std::move(g));
  }
  for (FormationGroup& g : m.groups) {
    for (std::size_t k = 0; k < g.members.size(); ++k) {
      AgentParams& a = m.agents[static_cast<std::size_t>(g.members[k])];
      // An agent in two groups (a reference that also holds a slot) keeps the one it holds a slot
      // in.
      if (a.group == nullptr || k > 0) {
        a.group = &g;
        a.member = static_cast<int>(k);
      }
    }
  }
}

void schedule_faults(Model& m) {
  const auto n = static_cast<std::size_t>(m.agent_count);
  // Only the agents a fault names hold values of their own.
  m.fault_at.assign(n, std::numeric_limits<double>::infinity());
  m.fault_mode.assign(n, FaultMode::kStop);
  m.fault_drift.assign(n, Vec3{});
  if (m.spec.faults.empty()) return;
  std::unordered_map<std::string, std::size_t> index;  // faults name listed agents only
  for (int i = 0; i < m.listed_count; ++i) index.emplace(m.ids[static_cast<std::size_t>(i)], i);
  for (const FaultSpec& f : m.spec.faults) {
    const auto it = index.find(f.agent);
    if (it == index.end()) {
      throw ScenarioError(f.where, "'" + f.agent + "' is not an agent id");
    }
    const std::size_t i = it->second;
    m.fault_at.set(i, f.at);
    m.fault_mode.set(i, f.mode);
    m.fault_drift.set(i, f.drift_velocity);
  }
}

// The safety filter: who runs it, what a body's sensor reading tells the others' filters, and
// whether every filtering agent sees far enough. A condition can bind only while its margin is
// below 2 v dt / gamma (v the fastest speed involved); both agents of a pair must see each other
// by then, or the half each one takes would not add up.
void prepare_safety_filter(Model& m) {
  const auto n = static_cast<std::size_t>(m.agent_count);
  m.max_speed.assign(n, 0.0);
  m.barrier_shares.assign(n, 0);
  const SafetySpec& safety = m.spec.safety;
  const bool on = safety.filter == SafetyFilter::kCbf;
  double fastest = 0.0;
  for (const double s : m.obstacle_speed) fastest = std::max(fastest, s);
  for (std::size_t i = 0; i < n; ++i) {
    AgentParams& a = m.agents[i];
    const bool moves = a.control != ControlLaw::kNone;
    const double drift = m.fault_mode[i] == FaultMode::kDrift ? norm(m.fault_drift[i]) : 0.0;
    m.max_speed[i] = std::max(moves ? a.u_max() : 0.0, drift);
    a.barrier = on && a.role != Role::kTarget && moves;
    m.barrier_shares[i] = a.barrier && a.senses_agents ? 1 : 0;
    if (a.role != Role::kTarget) fastest = std::max(fastest, m.max_speed[i]);
  }
  if (!on) return;
  // With a declared delay tau the margins are taken (v_i + v_j) tau short (barrier.hpp), so a
  // condition binds that much farther out.
  const double tau = m.profiles.front().delay;
  const double needed = 2.0 * m.max_radius + 2.0 * m.spec.apf.d_safe +
                        2.0 * fastest * m.spec.dt / safety.gamma + 2.0 * fastest * tau +
                        2.0 * kBarrierMargin;
  for (std::size_t i = 0; i < n; ++i) {
    const AgentParams& a = m.agents[i];
    if (!a.barrier || !(a.senses_agents || a.senses_obstacles) || a.sensor_range() >= needed)
      continue;
    SourceLocation where = m.where(static_cast<int>(i));
    where.key += ".sensor_range";
    throw ScenarioError(where, "the safety filter needs a sensor range of at least " +
                                   std::to_string(needed) + " m (2 max radius + 2 d_safe + " +
                                   "2 fastest speed (dt / gamma + asynchrony.max_delay)), got " +
                                   std::to_string(a.sensor_range()));
  }
}

// A number for a message: shortest round trip, as the loader writes them.
std::string number_text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Bodies that overlap at t = 0 would be counted as a collision before anything moved: a start
// inside an obstacle (its surface distance below the radius) or two bodies closer than the sum
// of their radii, without the d_safe buffers of (5)/(6). The first one found is a load error
// unless the scenario says it is intended (allow_initial_overlap).
void check_initial_overlap(const Model& m) {
  if (m.spec.allow_initial_overlap || m.physical.empty()) return;
  const auto overlap = [&](int i, const std::string& what) {
    SourceLocation where = m.where(i);
    where.key += ".start";
    throw ScenarioError(where, "the body of '" + m.ids[static_cast<std::size_t>(i)] + "' " + what +
                                   " at t = 0; move the start, or set "
                                   "'allow_initial_overlap: true' if this is intended");
  };
  const std::vector<Vec3> starts = m.start_positions();
  PointGrid grid;
  grid.build(starts, std::max(2.0 * m.max_radius, 1e-3));
  const double cell = grid.cell_size();
  // Obstacles: every body within the shape's x-y reach of its centre, ring by ring (a cylinder of
  // unbounded height reaches every z, so a 3D radius query would miss bodies above it).
  for (std::size_t k = 0; k < m.obstacle_geometry.size(); ++k) {
    const ObstacleGeometry& g = m.obstacle_geometry[k];
    const Vec3& c = m.obstacle_start[k];
    const double reach = m.obstacle_xy_extent[k] + m.max_radius;
    const int rings = static_cast<int>(std::min(std::ceil(reach / cell) + 1.0, 1e6));
    for (int ring = 0; ring <= rings; ++ring) {
      const bool inside = grid.for_each_in_ring(c, ring, [&](int i) {
        const double r = m.body_radius[static_cast<std::size_t>(i)];
        if (r < 0.0) return;  // a virtual target has no body
        const double d = surface_distance(g, c, starts[static_cast<std::size_t>(i)]).distance;
        if (d < r) {
          overlap(i, "overlaps obstacle '" + m.obstacle_ids[k] + "' (surface distance " +
                         number_text(d) + " m < radius " + number_text(r) + " m)");
        }
      });
      if (!inside) break;
    }
  }
  // Pairs of bodies: each pair once (j > i), first by index.
  for (const int i : m.physical) {
    const auto ui = static_cast<std::size_t>(i);
    const double ri = m.body_radius[ui];
    const Vec3& p = starts[ui];
    int other = -1;
    double gap = 0.0;
    grid.for_each_within(p, ri + m.max_radius, [&](int j) {
      const double rj = m.body_radius[static_cast<std::size_t>(j)];
      if (j <= i || rj < 0.0 || (other >= 0 && j > other)) return;
      const double d = norm(starts[static_cast<std::size_t>(j)] - p);
      if (d < ri + rj) {
        other = j;
        gap = d;
      }
    });
    if (other >= 0) {
      const double rj = m.body_radius[static_cast<std::size_t>(other)];
      overlap(i, "overlaps the body of '" + m.ids[static_cast<std::size_t>(other)] + "' (centres " +
                     number_text(gap) + " m apart < radii " + number_text(ri + rj) + " m)");
    }
  }
}

// The asynchrony model's commands in flight: max_delay / dt + 1 an agent, 64 bytes each.
double held_bytes(const ScenarioSpec& s, double agents) {
  if (!(s.asynchrony.max_delay > 0.0)) return 0.0;
  return (std::round(s.asynchrony.max_delay / s.dt) + 1.0) * agents * 64.0;
}

}  // namespace

RunSize estimate_run_size(const ScenarioSpec& s) {
  RunSize size;
  size.steps = s.duration / s.dt;
  const GenerateSpec& g = s.generate;
  const double generated =
      g.swarms > 0 ? static_cast<double>(g.swarms) * (1.0 + g.leaders + g.followers) : 0.0;
  size.agents = static_cast<double>(s.agents.size()) + generated;
  const NetworkSpec& n = s.network;
  const bool network = n.delay > 0.0 || n.drop > 0.0 || !n.outages.empty();
  size.delay_steps = network ? n.delay / s.dt : 0.0;
  // The delay ring holds, per step of delay and per agent, a position, a velocity, the
  // controller memory and (with heartbeats) a row of at most 64 heartbeats.
  const bool gossip = !s.faults.empty() || s.resilience.reconfigure || s.resilience.elect_leader;
  const double published = 2.0 * sizeof(Vec3) + sizeof(AgentMemory) + (gossip ? 64.0 * 8.0 : 0.0);
  const double ring =
      network ? (std::round(size.delay_steps) + 1.0) * size.agents * published : 0.0;
  const double replay = s.output.replay ? 2.0 * sizeof(Vec3) * s.output.replay_samples : 0.0;
  const double obstacles = 256.0 * (static_cast<double>(s.obstacles.size()) +
                                    (g.obstacle_radius > 0.0 ? std::max(0, g.swarms) : 0));
  // A listed agent may have a body of its own, and so a profile (and its entry in the lookup).
  const double bodies = static_cast<double>(s.agents.size()) * (sizeof(ControlProfile) + 128.0);
  size.ring_bytes = ring;
  size.bytes = size.agents * kBytesPerAgent + bodies + ring + held_bytes(s, size.agents) + replay +
               obstacles;
  return size;
}

SizeProblem check_run_size(const ScenarioSpec& s) {
  const RunSize size = estimate_run_size(s);
  const auto gib = [](double bytes) { return number_text(bytes / (1024.0 * 1024.0 * 1024.0)); };
  if (!(size.steps >= 0.5)) {
    return {"duration", "duration " + number_text(s.duration) + " s is less than half of dt " +
                            number_text(s.dt) + " s, so the run would take 0 steps; give " +
                            "duration >= dt"};
  }
  if (size.steps > static_cast<double>(kMaxSteps) + 0.5) {
    return {"duration", "duration / dt = " + number_text(s.duration) + " / " + number_text(s.dt) +
                            " = " + number_text(size.steps) + " steps, more than the limit of " +
                            std::to_string(kMaxSteps) + "; shorten duration or raise dt"};
  }
  if (size.agents > static_cast<double>(kMaxAgents)) {
    return {s.generate.swarms > 0 ? "generate.swarms" : "agents",
            "the scenario has " + number_text(size.agents) + " agents, more than the limit of " +
                std::to_string(kMaxAgents) + "; generate fewer swarms or smaller ones"};
  }
  if (size.delay_steps > static_cast<double>(kMaxDelaySteps) + 0.5) {
    return {"network.delay", "delay / dt = " + number_text(s.network.delay) + " / " +
                                 number_text(s.dt) + " = " + number_text(size.delay_steps) +
                                 " steps of messages in flight, more than the limit of " +
                                 std::to_string(kMaxDelaySteps) + "; give a shorter delay"};
  }
  if (size.bytes > kMaxRunBytes && held_bytes(s, size.agents) > 0.5 * size.bytes) {
    return {"asynchrony.max_delay", "the run would need about " + gib(size.bytes) +
                                        " GiB of memory, more than the limit of " +
                                        gib(kMaxRunBytes) +
                                        " GiB; give a shorter max_delay or use fewer agents"};
  }
  if (size.bytes > kMaxRunBytes) {
    const bool ring = size.ring_bytes > 0.5 * size.bytes;
    return {ring ? "network.delay" : (s.generate.swarms > 0 ? "generate.swarms" : "agents"),
            "the run would need about " + gib(size.bytes) + " GiB of memory, more than the " +
                "limit of " + gib(kMaxRunBytes) + " GiB; use fewer agents" +
                (ring ? " or a shorter delay" : "")};
  }
  return {};
}

std::vector<Vec3> Model::start_positions() const {
  std::vector<Vec3> out;
  out.reserve(agents.size());
  for (const AgentParams& a : agents) out.push_back(a.origin);
  return out;
}

SourceLocation Model::where(int i) const {
  if (i < listed_count) return spec.agents[static_cast<std::size_t>(i)].where;
  return {spec.source, 0, 0, "generate (agent " + ids[static_cast<std::size_t>(i)] + ")"};
}

std::vector<Vec3> draw_starts(const ScenarioSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::vector<Vec3> starts;
  starts.reserve(spec.agents.size());
  std::vector<ObstacleGeometry> geometry;
  for (const ObstacleSpec& o : spec.obstacles) geometry.push_back(make_geometry(o));

  const auto fits = [&](std::size_t i, const Vec3& p) {
    const AgentSpec& a = spec.agents[i];
    if (a.role == Role::kTarget) return true;  // a virtual target has no body
    for (std::size_t j = 0; j < i; ++j) {
      const AgentSpec& b = spec.agents[j];
      if (b.role == Role::kTarget) continue;
      if (agent_effective_distance(norm(p - starts[j]), a.radius, b.radius, spec.apf.d_safe) < 0)
        return false;
    }
    for (std::size_t k = 0; k < geometry.size(); ++k) {
      const double s = surface_distance(geometry[k], spec.obstacles[k].center, p).distance;
      if (obstacle_effective_distance(s, a.radius, spec.apf.d_safe) < 0) return false;
    }
    return true;
  };

  for (std::size_t i = 0; i < spec.agents.size(); ++i) {
    const AgentSpec& a = spec.agents[i];
    if (a.start) {
      starts.push_back(*a.start);
      continue;
    }
    const RegionSpec& r = *a.start_region;
    Vec3 p;
    bool ok = false;
    for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
      const double ux = uniform01(rng);
      const double uy = uniform01(rng);
      const double uz = uniform01(rng);
      p = {r.min.x + ux * (r.max.x - r.min.x), r.min.y + uy * (r.max.y - r.min.y),
           r.min.z + uz * (r.max.z - r.min.z)};
      ok = fits(i, p);
    }
    if (!ok) {
      SourceLocation where = a.where;
      where.key += ".start_region";
      throw ScenarioError(where,
                          "no start inside the region keeps clear of the other agents and "
                          "obstacles after 1000 draws; make the region larger");
    }
    starts.push_back(p);
  }
  return starts;
}

void communication_graph(const Model& model, std::span<const Vec3> positions, const PointGrid* grid,
                         Digraph& out) {
  // Fixed edges plus, for every agent i with comm_range > 0, every agent within that range
  // (the receiver's range): CSR built in one pass, in ascending sender order per receiver.
  const int n = model.agent_count;
  out.nodes = n;
  out.offsets.resize(static_cast<std::size_t>(n) + 1);
  out.sources.clear();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    out.offsets[ui] = static_cast<int>(out.sources.size());
    const std::size_t first = out.sources.size();
    // The fixed edges in one copy (most agents have no radio range and nothing else).
    const std::span<const int> fixed = model.fixed_graph.in_neighbours(i);
    out.sources.insert(out.sources.end(), fixed.begin(), fixed.end());
    const double range = model.comm_range[ui];
    const std::span<const int> gated = model.gated_graph.offsets.empty()
                                           ? std::span<const int>()
                                           : model.gated_graph.in_neighbours(i);
    if (range > 0.0 && !gated.empty()) {
      // Only the listed agents, each while it is within range.
      for (int j : gated) {
        if (norm_squared(positions[static_cast<std::size_t>(j)] - positions[ui]) <= range * range) {
          out.sources.push_back(j);
        }
      }
      std::sort(out.sources.begin() + static_cast<std::ptrdiff_t>(first), out.sources.end());
      out.sources.erase(
          std::unique(out.sources.begin() + static_cast<std::ptrdiff_t>(first), out.sources.end()),
          out.sources.end());
    } else if (range > 0.0 && grid == nullptr && model.nearest_leaders[ui] <= 0 && n <= 64) {
      // All pairs in a small scene: the fixed edges and every agent in range as bits, read out
      // in ascending order, which is the sorted union the sort below makes.
      std::uint64_t heard = 0;
      for (int j : fixed) heard |= std::uint64_t{1} << j;
      for (int j = 0; j < n; ++j) {
        if (j != i &&
            norm_squared(positions[static_cast<std::size_t>(j)] - positions[ui]) <= range * range) {
          heard |= std::uint64_t{1} << j;
        }
      }
      out.sources.resize(first);
      for (; heard != 0; heard &= heard - 1) out.sources.push_back(std::countr_zero(heard));
    } else if (range > 0.0) {
      const int nearest = model.nearest_leaders[ui];
      const auto add = [&](int j) {
        if (j == i) return;
        if (nearest > 0 && model.agents[static_cast<std::size_t>(j)].role != Role::kLeader) return;
        out.sources.push_back(j);
      };
      if (grid != nullptr) {
        grid->for_each_within(positions[ui], range, add);
      } else {
        // The all-pairs search, with the grid's own test (|d|^2 <= r^2) so both agree exactly.
        for (int j = 0; j < n; ++j) {
          if (norm_squared(positions[static_cast<std::size_t>(j)] - positions[ui]) <=
              range * range) {
            add(j);
          }
        }
      }
      if (nearest > 0) {
        // A radio that pairs with k peers: the k nearest leaders in range (ties by index), on
        // top of the fixed links, which it always hears.
        const std::size_t fixed = model.fixed_graph.in_neighbours(i).size();
        const auto begin = out.sources.begin() + static_cast<std::ptrdiff_t>(first + fixed);
        const auto is_fixed = [&](int j) {
          const auto f = model.fixed_graph.in_neighbours(i);
          return std::find(f.begin(), f.end(), j) != f.end();
        };
        out.sources.erase(std::remove_if(begin, out.sources.end(), is_fixed), out.sources.end());
        const auto closer = [&](int a, int b) {
          const double da = norm_squared(positions[static_cast<std::size_t>(a)] - positions[ui]);
          const double db = norm_squared(positions[static_cast<std::size_t>(b)] - positions[ui]);
          return da < db || (da == db && a < b);
        };
        std::sort(begin, out.sources.end(), closer);
        out.sources.resize(
            std::min(out.sources.size(), first + fixed + static_cast<std::size_t>(nearest)));
      }
      std::sort(out.sources.begin() + static_cast<std::ptrdiff_t>(first), out.sources.end());
      out.sources.erase(
          std::unique(out.sources.begin() + static_cast<std::ptrdiff_t>(first), out.sources.end()),
          out.sources.end());
    }
  }
  out.offsets[static_cast<std::size_t>(n)] = static_cast<int>(out.sources.size());
}

Digraph communication_graph(const Model& model, const std::vector<Vec3>& positions) {
  PointGrid grid;
  if (model.has_range_links) grid.build(positions, std::max(model.max_sensor_range, 1e-3));
  Digraph g;
  communication_graph(model, positions, &grid, g);
  return g;
}

Model compile(ScenarioSpec spec) {
  // Sizes before anything of that size is allocated (the loader has said so at the key already;
  // a spec built in code meets the same limits here).
  if (const SizeProblem problem = check_run_size(spec); !problem.key.empty()) {
    throw ScenarioError({spec.source, 0, 0, problem.key}, problem.message);
  }
  Model m;
  m.spec = std::move(spec);
  const ScenarioSpec& s = m.spec;
  const std::size_t listed = s.agents.size();
  const std::size_t generated =
      s.generate.swarms > 0
          ? static_cast<std::size_t>(s.generate.swarms) *
                static_cast<std::size_t>(1 + s.generate.leaders + s.generate.followers)
          : 0;
  if (listed + generated == 0) {
    throw ScenarioError({s.source, 0, 0, "agents"},
                        "the scenario has no agents; list some under `agents` or set "
                        "generate.swarms");
  }
  m.listed_count = static_cast<int>(listed);
  m.kind.reserve(listed + generated);
  m.body_radius.reserve(listed + generated);

  // Shared tables first, sized once: the agents point into them.
  m.profiles.push_back({s.controller, s.apf, s.dt, s.safety, 0.0, s.resilience, s.scaling});
  if (s.safety.delay_margin) m.profiles.back().delay = s.asynchrony.max_delay;
  BodyProfiles bodies(m.profiles);  // after profiles[0] is whole: each body copies it
  m.motions.reserve(listed + static_cast<std::size_t>(std::max(0, s.generate.swarms)));
  m.dynamics.reserve(listed + 1);
  m.goals.reserve(listed);
  for (const AgentSpec& a : s.agents) m.dynamics.push_back(a.dynamics);
  {
    DynamicsSpec generated_dynamics;
    for (const KindSpec& k : s.kinds) {
      if (k.name == s.generate.kind) generated_dynamics = k.dynamics;
    }
    m.dynamics.push_back(generated_dynamics);
  }
  m.kind_names.push_back("");
  for (const KindSpec& k : s.kinds) m.kind_names.push_back(k.name);

  m.agents.reserve(listed + generated);
  const std::vector<Vec3> listed_starts = draw_starts(s);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < listed; ++i) {
    const AgentSpec& a = s.agents[i];
    if (!index.emplace(a.id, static_cast<int>(i)).second) {
      throw ScenarioError(a.where, "duplicate agent id '" + a.id + "'; ids must be unique");
    }
    AgentParams p;
    p.index = static_cast<int>(i);
    p.role = a.role;
    p.control = a.control;
    p.senses_obstacles = a.senses_obstacles;
    p.senses_agents = a.senses_agents;
    p.planar = a.planar;
    p.offset = a.offset;
    p.origin = listed_starts[i];
    if (a.goal) {
      m.goals.push_back(*a.goal);  // reserved: the records point into it
      p.goal = &m.goals.back();
    }
    // A registered law's binding rides in a profile of the agent's own.
    p.profile =
        bodies.get(a.u_max, a.radius, a.sensor_range, &m.dynamics[i],
                   a.control == ControlLaw::kCustom ? &bind_registered_law(a, m.laws) : nullptr);
    if (a.control == ControlLaw::kPath) {
      // Paths must be within the agent's speed bound (1), or the agent cannot follow them.
      const double needed = path_max_speed(a.motion);
      if (needed > a.u_max * (1.0 + 1e-12)) {
        SourceLocation where = a.where;
        where.key += ".motion";
        throw ScenarioError(where, "the motion needs up to " + std::to_string(needed) +
                                       " m/s but u_max is " + std::to_string(a.u_max) +
                                       "; lower the speed or raise u_max");
      }
      m.motions.push_back(a.motion);
      p.motion = &m.motions.back();
    }
    m.agents.push_back(p);
    std::uint16_t kind = 0;
    for (std::size_t k = 0; k < s.kinds.size(); ++k) {
      if (s.kinds[k].name == a.kind) kind = static_cast<std::uint16_t>(k + 1);
    }
    add_cold(m, a.id, kind);
    m.start_heading.push_back(a.heading);
    m.goal_tolerance.push_back(a.goal_tolerance);
    m.comm_range.push_back(a.comm_range);
    m.nearest_leaders.push_back(a.comm_nearest_leaders);
  }

  // Fixed links from `hears`, then the generated swarms with theirs.
  std::vector<std::pair<int, int>> edges;
  std::vector<std::pair<int, int>> gated;  // hears_only_listed: listed, heard only within range
  for (std::size_t i = 0; i < listed; ++i) {
    const AgentSpec& a = s.agents[i];
    for (const std::string& j : a.hears) {
      const auto it = index.find(j);
      if (it == index.end() || it->second == static_cast<int>(i)) {
        SourceLocation where = a.where;
        where.key += ".hears";
        throw ScenarioError(where, "'" + j + "' is not another agent's id");
      }
      // A radio that pairs only with the listed agents: those links are gated by range.
      (a.hears_only_listed ? gated : edges).emplace_back(static_cast<int>(i), it->second);
    }
  }
  {
    // Exact sizes: the listed obstacles and one per generated swarm.
    const std::size_t obstacles =
        s.obstacles.size() + (s.generate.obstacle_radius > 0.0
                                  ? static_cast<std::size_t>(std::max(0, s.generate.swarms))
                                  : 0);
    m.obstacle_geometry.reserve(obstacles);
    m.obstacle_ids.reserve(obstacles);
    m.obstacle_start.reserve(obstacles);
  }
  for (const ObstacleSpec& o : s.obstacles) {
    m.obstacle_geometry.push_back(make_geometry(o));
    m.obstacle_ids.push_back(o.id);
    m.obstacle_start.push_back(o.center);
    m.obstacle_motion.push_back(o.motion);
    m.obstacles_move = m.obstacles_move || o.motion.type != PathType::kStatic;
  }
  generate_swarms(m, bodies, edges);
  m.obstacle_motion.resize(m.obstacle_geometry.size(), PathSpec{});  // generated: static
  if (s.mission) plan_mission(m, index, edges);
  for (const PathSpec& motion : m.obstacle_motion) {
    m.obstacle_speed.push_back(path_max_speed(motion));
  }
  for (const ObstacleGeometry& g : m.obstacle_geometry) {
    m.obstacle_xy_extent.push_back(
        g.shape == ObstacleShape::kBox ? std::hypot(g.half_extents.x, g.half_extents.y) : g.radius);
  }
  m.agent_count = static_cast<int>(m.agents.size());
  // The generated agents share their cold values (no limit on nearest leaders).
  const auto count = static_cast<std::size_t>(m.agent_count);
  m.start_heading.resize(count, kGeneratedHeading);
  m.goal_tolerance.resize(count, kGeneratedGoalTolerance);
  m.comm_range.resize(count, kGeneratedCommRange);
  m.nearest_leaders.resize(count, 0);
  m.fixed_graph = make_digraph(m.agent_count, edges);
  // No gated edge (the generated fields): no graph, rather than agent_count + 1 zero offsets.
  if (!gated.empty()) m.gated_graph = make_digraph(m.agent_count, gated);

  for (const AgentParams& a : m.agents) {
    switch (a.role) {
      case Role::kTarget:
        ++m.targets;
        break;
      case Role::kLeader:
        ++m.leaders;
        break;
      case Role::kFollower:
        ++m.followers;
        break;
    }
    m.body_radius.push_back(a.role == Role::kTarget ? -1.0 : a.radius());
    if (a.role != Role::kTarget) {
      m.physical.push_back(a.index);
      m.max_radius = std::max(m.max_radius, a.radius());
    }
    m.max_sensor_range = std::max(m.max_sensor_range, a.sensor_range());
  }
  m.physical.shrink_to_fit();
  for (double r : m.comm_range) m.has_range_links = m.has_range_links || r > 0.0;

  check_initial_overlap(m);
  const Digraph initial = communication_graph(m, m.start_positions());
  check_assumptions(m, initial);
  compute_references(m, initial);
  upstream_leaders(m, m.fixed_graph, m.upstream_offsets, m.upstream_leaders);
  m.upstream_leaders.shrink_to_fit();  // grown by doubling: up to twice what it holds
  build_groups(m);
  schedule_faults(m);
  prepare_safety_filter(m);
  for (const OutageSpec& o : m.spec.network.outages) {
    m.outages.push_back({index.at(o.from), index.at(o.to), o.start, o.end});
  }

  m.steps = std::llround(s.duration / s.dt);  // in [1, kMaxSteps] by check_run_size
  return m;
}

}  // namespace cohort
