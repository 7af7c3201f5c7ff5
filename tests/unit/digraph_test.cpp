#include "cohort/graph/digraph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace cohort {
namespace {

using Edges = std::vector<std::pair<int, int>>;  // (receiver, sender)

Digraph graph(int n, const Edges& e) { return make_digraph(n, e); }

TEST(MakeDigraph, SortsDeduplicatesAndDropsSelfLoops) {
  const Digraph g = graph(4, {{2, 3}, {2, 0}, {2, 3}, {1, 1}, {0, 2}, {2, 1}, {3, 3}, {0, 2}});
  EXPECT_EQ(g.nodes, 4);
  EXPECT_EQ(g.edge_count(), 4);
  ASSERT_EQ(g.offsets.size(), 5u);
  EXPECT_EQ(std::vector<int>(g.in_neighbours(0).begin(), g.in_neighbours(0).end()),
            (std::vector<int>{2}));
  EXPECT_TRUE(g.in_neighbours(1).empty());
  EXPECT_EQ(std::vector<int>(g.in_neighbours(2).begin(), g.in_neighbours(2).end()),
            (std::vector<int>{0, 1, 3}));
  EXPECT_TRUE(g.in_neighbours(3).empty());
  EXPECT_THROW(graph(3, {{0, 3}}), std::invalid_argument);
  EXPECT_EQ(graph(0, {}).edge_count(), 0);
}

TEST(Laplacian, HandBuiltFourNodeGraph) {
  // 0 hears 1 and 2; 1 hears 0; 2 hears nobody; 3 hears 1 and 2.
  const Digraph g = graph(4, {{0, 1}, {0, 2}, {1, 0}, {3, 1}, {3, 2}});
  const std::vector<double> l = laplacian(g);
  const std::vector<double> want = {2,  -1, -1, 0,  //
                                    -1, 1,  0,  0,  //
                                    0,  0,  0,  0,  //
                                    0,  -1, -1, 2};
  EXPECT_EQ(l, want);
  for (int i = 0; i < 4; ++i) {
    double row = 0;
    for (int j = 0; j < 4; ++j) row += l[i * 4 + j];
    EXPECT_EQ(row, 0.0);
  }
  // Node 2 hears nobody (eigenvalue 0), nobody hears 3 (eigenvalue 2); the block {0, 1}
  // [[2, -1], [-1, 1]] gives (3 +- sqrt 5) / 2.
  const auto ev = laplacian_eigenvalues(g);
  ASSERT_EQ(ev.size(), 4u);
  std::vector<double> re;
  for (const auto& z : ev) {
    EXPECT_NEAR(z.imag(), 0.0, 1e-12);
    re.push_back(z.real());
  }
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], 0.0, 1e-12);
  EXPECT_NEAR(re[1], (3 - std::sqrt(5.0)) / 2, 1e-12);
  EXPECT_NEAR(re[2], 2.0, 1e-12);
  EXPECT_NEAR(re[3], (3 + std::sqrt(5.0)) / 2, 1e-12);
}

TEST(Laplacian, RowsSumToZeroOnRandomGraphs) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 10;
    Edges e;
    std::uniform_int_distribution<int> node(0, n - 1);
    for (int k = 0; k < 3 * n; ++k) e.push_back({node(rng), node(rng)});
    const Digraph g = graph(n, e);
    const std::vector<double> l = laplacian(g);
    for (int i = 0; i < n; ++i) {
      double row = 0;
      for (int j = 0; j < n; ++j) row += l[i * n + j];
      EXPECT_EQ(row, 0.0);
      EXPECT_EQ(l[i * n + i], static_cast<double>(g.in_neighbours(i).size()));
    }
  }
}

TEST(Laplacian, EigenvaluesOfACycle) {
  // Directed 3-cycle: L = I - P, eigenvalues 1 - w^k for the cube roots of unity w.
  const auto ev = laplacian_eigenvalues(graph(3, {{1, 0}, {2, 1}, {0, 2}}));
  ASSERT_EQ(ev.size(), 3u);
  std::vector<double> re;
  for (const auto& z : ev) re.push_back(z.real());
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], 0.0, 1e-12);
  EXPECT_NEAR(re[1], 1.5, 1e-12);
  EXPECT_NEAR(re[2], 1.5, 1e-12);
  double max_imag = 0;
  for (const auto& z : ev) max_imag = std::max(max_imag, std::abs(z.imag()));
  EXPECT_NEAR(max_imag, std::sqrt(3.0) / 2, 1e-12);
}

TEST(ReachableFrom, ChainAndTwoComponents) {
  // Chain 0 -> 1 -> 2 -> 3 (i+1 hears i).
  const Digraph chain = graph(4, {{1, 0}, {2, 1}, {3, 2}});
  const int r0[] = {0};
  EXPECT_EQ(reachable_from(chain, r0), (std::vector<bool>{true, true, true, true}));
  const int r2[] = {2};
  EXPECT_EQ(reachable_from(chain, r2), (std::vector<bool>{false, false, true, true}));

  // Components {0 -> 1, 0 -> 2} and {3 <-> 4}; 5 isolated.
  const Digraph two = graph(6, {{1, 0}, {2, 0}, {3, 4}, {4, 3}});
  const int a[] = {1};
  EXPECT_EQ(reachable_from(two, a), (std::vector<bool>{false, true, false, false, false, false}));
  const int b[] = {0, 4};
  EXPECT_EQ(reachable_from(two, b), (std::vector<bool>{true, true, true, true, true, false}));
  EXPECT_EQ(reachable_from(two, {}), std::vector<bool>(6, false));
}

TEST(SpanningTree, HandCases) {
  EXPECT_TRUE(has_directed_spanning_tree(graph(1, {})));
  EXPECT_FALSE(has_directed_spanning_tree(graph(0, {})));
  EXPECT_FALSE(has_directed_spanning_tree(graph(2, {})));
  // Chain, rooted at 0 and rooted at the far end.
  EXPECT_TRUE(has_directed_spanning_tree(graph(4, {{1, 0}, {2, 1}, {3, 2}})));
  EXPECT_TRUE(has_directed_spanning_tree(graph(4, {{0, 1}, {1, 2}, {2, 3}})));
  // Star out of root 2.
  EXPECT_TRUE(has_directed_spanning_tree(graph(5, {{0, 2}, {1, 2}, {3, 2}, {4, 2}})));
  // Star into 2 (everyone sends to 2): 2 hears all, nobody reaches everyone.
  EXPECT_FALSE(has_directed_spanning_tree(graph(4, {{2, 0}, {2, 1}, {2, 3}})));
  // Two roots 0 and 3 that cannot reach each other, both feeding 1 and 2.
  EXPECT_FALSE(has_directed_spanning_tree(graph(4, {{1, 0}, {2, 0}, {1, 3}, {2, 3}})));
  // A cycle 0 -> 1 -> 2 -> 0 plus a pendant 3 hearing 1: rooted anywhere on the cycle.
  EXPECT_TRUE(has_directed_spanning_tree(graph(4, {{1, 0}, {2, 1}, {0, 2}, {3, 1}})));
  // The same cycle plus a pendant 3 that only sends to the cycle: 3 is the unique root.
  EXPECT_TRUE(has_directed_spanning_tree(graph(4, {{1, 0}, {2, 1}, {0, 2}, {0, 3}})));
  // Cycle plus an isolated node.
  EXPECT_FALSE(has_directed_spanning_tree(graph(4, {{1, 0}, {2, 1}, {0, 2}})));
  // Root discovered late in index order (the candidate search must not stop at node 0).
  EXPECT_TRUE(has_directed_spanning_tree(graph(5, {{0, 4}, {1, 0}, {2, 0}, {3, 2}})));
}

int zero_eigenvalues(const Digraph& g) {
  int zeros = 0;
  for (const auto& z : laplacian_eigenvalues(g)) zeros += std::abs(z) < 1e-9 ? 1 : 0;
  return zeros;
}

TEST(SpanningTree, AgreesWithSimpleZeroEigenvalue) {
  std::mt19937 rng(99);
  int with_tree = 0;
  int without = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 8;
    std::uniform_int_distribution<int> node(0, n - 1);
    // Sweep the density so both answers are common.
    const int m = std::uniform_int_distribution<int>(0, 2 * n)(rng);
    Edges e;
    for (int k = 0; k < m; ++k) e.push_back({node(rng), node(rng)});
    const Digraph g = graph(n, e);
    const bool tree = has_directed_spanning_tree(g);
    // Reference by definition: some node reaches all.
    bool by_definition = false;
    for (int r = 0; r < n && !by_definition; ++r) {
      const int root[] = {r};
      const auto marks = reachable_from(g, root);
      by_definition = std::all_of(marks.begin(), marks.end(), [](bool b) { return b; });
    }
    ASSERT_EQ(tree, by_definition) << "trial " << trial;
    ASSERT_EQ(tree, zero_eigenvalues(g) == 1) << "trial " << trial;
    (tree ? with_tree : without) += 1;
  }
  EXPECT_GT(with_tree, 100);
  EXPECT_GT(without, 100);
}

TEST(SpanningTree, LargeGraphIsLinearTime) {
  const int n = 100000;
  std::mt19937 rng(5);
  // A random recursive tree over shuffled labels (so the root is not node 0), plus random edges
  // among the other nodes; nothing ever points into the root, so it is the only possible root.
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(label.begin(), label.end(), rng);
  const int root = label[0];
  Edges e;
  for (int i = 1; i < n; ++i) {
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(rng);
    e.push_back({label[i], label[parent]});
  }
  std::uniform_int_distribution<int> non_root(1, n - 1);
  for (int k = 0; k < 2 * n; ++k) e.push_back({label[non_root(rng)], label[non_root(rng)]});
  const Digraph g = graph(n, e);

  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(has_directed_spanning_tree(g));
  const int roots[] = {root};
  const auto marks = reachable_from(g, roots);
  EXPECT_TRUE(std::all_of(marks.begin(), marks.end(), [](bool b) { return b; }));
  // The root hears nobody, so nothing else can reach it: it is the unique root.
  EXPECT_TRUE(g.in_neighbours(root).empty());

  // Remove every in-edge of one non-root node: now two nodes hear nobody, so no root exists.
  Edges e2 = e;
  const int orphan = label[n - 1];
  std::erase_if(e2, [&](const std::pair<int, int>& x) { return x.first == orphan; });
  const Digraph g2 = graph(n, e2);
  EXPECT_FALSE(has_directed_spanning_tree(g2));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0);
}

}  // namespace
}  // namespace cohort
