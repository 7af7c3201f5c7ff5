#include "cohort/graph/digraph.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

// Eigen's own headers trip GCC's -Wmaybe-uninitialized at -O2 when they are not included as
// system headers (e.g. a plain -I build); the warning is inside Eigen, not in our code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace cohort {
namespace {

// Out-neighbour lists (sender -> receivers) in CSR form: the direction information flows.
struct OutLists {
  std::vector<int> offsets;
  std::vector<int> targets;
};

OutLists out_lists(const Digraph& g) {
  OutLists out;
  out.offsets.assign(static_cast<std::size_t>(g.nodes) + 1, 0);
  for (int s : g.sources) ++out.offsets[static_cast<std::size_t>(s) + 1];
  for (int i = 0; i < g.nodes; ++i) out.offsets[i + 1] += out.offsets[i];
  out.targets.resize(g.sources.size());
  std::vector<int> cursor(out.offsets.begin(), out.offsets.end() - 1);
  for (int receiver = 0; receiver < g.nodes; ++receiver) {
    for (int sender : g.in_neighbours(receiver)) out.targets[cursor[sender]++] = receiver;
  }
  return out;
}

// Breadth-first marking from `root` over nodes not yet marked; `queue` is scratch space.
void mark_from(const OutLists& out, int root, std::vector<bool>& marks, std::vector<int>& queue) {
  if (marks[root]) return;
  queue.clear();
  queue.push_back(root);
  marks[root] = true;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    for (int k = out.offsets[v]; k < out.offsets[v + 1]; ++k) {
      const int w = out.targets[k];
      if (!marks[w]) {
        marks[w] = true;
        queue.push_back(w);
      }
    }
  }
}

}  // namespace

Digraph make_digraph(int nodes, std::span<const std::pair<int, int>> receiver_sender) {
  if (nodes < 0) throw std::invalid_argument("make_digraph: negative node count");
  Digraph g;
  g.nodes = nodes;
  g.offsets.assign(static_cast<std::size_t>(nodes) + 1, 0);
  for (const auto& [receiver, sender] : receiver_sender) {
    if (receiver < 0 || receiver >= nodes || sender < 0 || sender >= nodes) {
      throw std::invalid_argument("make_digraph: node index out of range");
    }
    if (receiver != sender) ++g.offsets[static_cast<std::size_t>(receiver) + 1];
  }
  for (int i = 0; i < nodes; ++i) g.offsets[i + 1] += g.offsets[i];
  g.sources.resize(static_cast<std::size_t>(g.offsets[nodes]));
  std::vector<int> cursor(g.offsets.begin(), g.offsets.end() - 1);
  for (const auto& [receiver, sender] : receiver_sender) {
    if (receiver != sender) g.sources[cursor[receiver]++] = sender;
  }
  // Sort and deduplicate each row, compacting in place (rows only ever move left).
  int write = 0;
  for (int i = 0; i < nodes; ++i) {
    const auto begin = g.sources.begin() + g.offsets[i];
    const auto end = g.sources.begin() + g.offsets[i + 1];
    std::sort(begin, end);
    const auto last = std::unique(begin, end);
    g.offsets[i] = write;
    for (auto it = begin; it != last; ++it) g.sources[static_cast<std::size_t>(write++)] = *it;
  }
  g.offsets[nodes] = write;
  g.sources.resize(static_cast<std::size_t>(write));
  return g;
}

std::vector<double> laplacian(const Digraph& graph) {
  const std::size_t n = static_cast<std::size_t>(graph.nodes);
  std::vector<double> l(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto in = graph.in_neighbours(static_cast<int>(i));
    l[i * n + i] = static_cast<double>(in.size());
    for (int j : in) l[i * n + static_cast<std::size_t>(j)] = -1.0;
  }
  return l;
}

std::vector<std::complex<double>> laplacian_eigenvalues(const Digraph& graph) {
  const int n = graph.nodes;
  if (n == 0) return {};
  const std::vector<double> l = laplacian(graph);
  const Eigen::MatrixXd m =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          l.data(), n, n);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/false);
  const Eigen::VectorXcd& values = solver.eigenvalues();
  return {values.data(), values.data() + values.size()};
}

std::vector<bool> reachable_from(const Digraph& graph, std::span<const int> roots) {
  const OutLists out = out_lists(graph);
  std::vector<bool> marks(static_cast<std::size_t>(graph.nodes), false);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(graph.nodes));
  for (int r : roots) {
    if (r < 0 || r >= graph.nodes) throw std::invalid_argument("reachable_from: root out of range");
    mark_from(out, r, marks, queue);
  }
  return marks;
}

bool has_directed_spanning_tree(const Digraph& graph) {
  const int n = graph.nodes;
  if (n == 0) return false;  // no node, so no root
  const OutLists out = out_lists(graph);
  std::vector<bool> marks(static_cast<std::size_t>(n), false);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(n));
  // Traverse from every still-unmarked node in turn. If any node reaches all, the last start
  // does: a root visited from an earlier start u would make u reach the last start too, so that
  // start would already have been marked. O(V + E) overall, then one check.
  int candidate = 0;
  for (int v = 0; v < n; ++v) {
    if (marks[v]) continue;
    candidate = v;
    mark_from(out, v, marks, queue);
  }
  std::fill(marks.begin(), marks.end(), false);
  mark_from(out, candidate, marks, queue);
  return queue.size() == static_cast<std::size_t>(n);
}

}  // namespace cohort
