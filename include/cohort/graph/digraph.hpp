#pragma once
// The directed communication graph: a_ij = 1 when agent i receives agent j's state. Stored as
// in-neighbour lists in CSR form, which is what each agent reads in the communicate phase.

#include <complex>
#include <span>
#include <utility>
#include <vector>

#include "cohort/export.hpp"

namespace cohort {

struct Digraph {
  int nodes = 0;
  // in-neighbours of i: sources[offsets[i] .. offsets[i+1]), sorted ascending, no duplicates.
  std::vector<int> offsets;  // [nodes + 1]
  std::vector<int> sources;  // [edges]

  std::span<const int> in_neighbours(int i) const {
    return {sources.data() + offsets[i], sources.data() + offsets[i + 1]};
  }
  int edge_count() const { return static_cast<int>(sources.size()); }
};

// Builds the graph from (receiver, sender) pairs; duplicates and self-loops are dropped.
// Precondition: every index in [0, nodes).
COHORT_API Digraph make_digraph(int nodes, std::span<const std::pair<int, int>> receiver_sender);

// Row-major dense Laplacian L = D - A with d_ii = sum_j a_ij (in-degree). [nodes * nodes]
COHORT_API std::vector<double> laplacian(const Digraph& graph);

// Eigenvalues of the Laplacian (Eigen's general eigen-solver), in no particular order.
COHORT_API std::vector<std::complex<double>> laplacian_eigenvalues(const Digraph& graph);

// marks[v] is true when information from one of `roots` reaches v along directed edges
// (sender -> receiver); roots themselves are marked.
COHORT_API std::vector<bool> reachable_from(const Digraph& graph, std::span<const int> roots);

// True when some node reaches every node: the graph has a directed spanning tree. The report
// (§2.1) states the equivalent spectral test: L has a simple zero eigenvalue.
COHORT_API bool has_directed_spanning_tree(const Digraph& graph);

}  // namespace cohort
