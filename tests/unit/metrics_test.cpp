#include "cohort/metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cohort/graph/digraph.hpp"
#include "cohort/model.hpp"

namespace cohort {
namespace {

using Edges = std::vector<std::pair<int, int>>;  // (receiver, sender)

// A model with only what leaders_reaching reads: each agent's role and law.
Model roles(const std::vector<Role>& r) {
  Model m;
  m.agent_count = static_cast<int>(r.size());
  m.agents.resize(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    m.agents[i].role = r[i];
    m.agents[i].control = r[i] == Role::kFollower ? ControlLaw::kContainment : ControlLaw::kNone;
  }
  return m;
}

std::vector<int> reaching(const Model& m, const Digraph& g, int follower) {
  std::vector<int> out, queue;
  leaders_reaching(m, g, follower, out, queue);
  return out;
}

TEST(LeadersReaching, LeadersThroughOtherFollowersNotThroughTargets) {
  // 0 a target, 1-4 leaders, 5-7 followers. 5 hears 6 (which hears 2 and 7, which hears 3 and
  // 5 back), 1 and the target; leader 4 reaches nobody; leader 2 hears the target, which does
  // not count (16). By hand: 5 is reached by 1, 2, 3; 7 by the same through 5; 4 by none.
  const Model m = roles({Role::kTarget, Role::kLeader, Role::kLeader, Role::kLeader, Role::kLeader,
                         Role::kFollower, Role::kFollower, Role::kFollower});
  const Digraph g =
      make_digraph(8, Edges{{5, 6}, {5, 1}, {5, 0}, {6, 2}, {6, 7}, {7, 3}, {7, 5}, {2, 0}});
  EXPECT_EQ(reaching(m, g, 5), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(reaching(m, g, 7), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(reaching(m, g, 6), (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(reaching(m, g, 4).empty());
}

TEST(LeadersReaching, SmallAndLargeGraphsGiveTheSameLeaders) {
  // Up to 64 agents the search runs on bit sets, above on lists: the same random graph, alone
  // (48 agents) and with 40 agents nobody hears added (88), must give every follower the same
  // leaders, in ascending order.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 47);
  std::vector<Role> r(48);
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i] = i % 7 == 0 ? Role::kTarget : (i % 3 == 0 ? Role::kLeader : Role::kFollower);
  }
  Edges e;
  for (int k = 0; k < 150; ++k) e.emplace_back(pick(rng), pick(rng));
  std::vector<Role> padded = r;
  padded.resize(88, Role::kLeader);
  const Model small = roles(r);
  const Model large = roles(padded);
  const Digraph gs = make_digraph(48, e);
  const Digraph gl = make_digraph(88, e);
  int nonempty = 0;
  for (int i = 0; i < 48; ++i) {
    if (r[static_cast<std::size_t>(i)] != Role::kFollower) continue;
    const std::vector<int> a = reaching(small, gs, i);
    EXPECT_EQ(a, reaching(large, gl, i)) << "follower " << i;
    nonempty += a.empty() ? 0 : 1;
  }
  EXPECT_GT(nonempty, 5);  // the comparison is not between empty sets
}

}  // namespace
}  // namespace cohort
