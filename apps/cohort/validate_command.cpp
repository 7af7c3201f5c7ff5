#include <algorithm>
#include <complex>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "cohort/graph/digraph.hpp"
#include "commands.hpp"
#include "format.hpp"
#include "load.hpp"

namespace cohort::cli {
namespace {

std::string vec_text(const Vec3& v) {
  std::string out(1, '[');
  out.append(sig(v.x, 4)).append(", ").append(sig(v.y, 4)).append(", ").append(sig(v.z, 4));
  out += ']';
  return out;
}

// Rows printed in columns as wide as their widest cell plus two spaces, so cells never run
// together; the last column is not padded.
void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line.append(width[c] + 2 - row[c].size(), ' ');
    }
    std::cout << line << '\n';
  }
}

// The number in "Assumption 2: ..." (0 when there is none), to list them in the report's order.
int assumption_number(const AssumptionCheck& c) {
  const auto at = c.statement.find("Assumption ");
  return at == std::string::npos ? 0 : std::atoi(c.statement.c_str() + at + 11);
}

// Above this many agents the dense Laplacian spectrum is not printed (O(n^3)).
constexpr int kSpectrumLimit = 60;
// Above this many agents only the first are listed.
constexpr int kAgentRows = 40;

}  // namespace

int validate_scenario(const std::string& scenario, const std::vector<std::string>& overrides) {
  try {
    const Model m = load_model(scenario, overrides);
    const ScenarioSpec& s = m.spec;
    std::cout << "scenario " << s.name << " (" << s.source << "): " << s.description << '\n'
              << "dt " << sig(s.dt, 4) << " s, duration " << sig(s.duration, 4) << " s (" << m.steps
              << " steps), seed " << s.seed << '\n'
              << "agents " << m.agent_count << ": " << m.targets << " targets, " << m.leaders
              << " leaders, " << m.followers << " followers; obstacles " << s.obstacles.size()
              << "\n\n";
    std::vector<std::vector<std::string>> table{
        {"id", "role", "kind", "control", "start", "radius", "u_max", "hears"}};
    // Large generated scenarios: the first agents only.
    const int shown = std::min(m.agent_count, kAgentRows);
    for (int i = 0; i < shown; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const AgentParams& a = m.agents[ui];
      std::string hears;
      for (int j : m.fixed_graph.in_neighbours(i)) {
        if (!hears.empty()) hears.append(" ");
        hears.append(m.ids[static_cast<std::size_t>(j)]);
      }
      if (m.comm_range[ui] > 0) {
        if (!hears.empty()) hears += ' ';
        hears.append("+range ").append(sig(m.comm_range[ui])).append(" m");
      }
      const std::string& kind = m.kind_names[m.kind[ui]];
      table.push_back({m.ids[ui], to_string(a.role), kind.empty() ? "-" : kind,
                       to_string(a.control), vec_text(m.start(static_cast<int>(ui))),
                       sig(a.radius()), sig(a.u_max()), hears.empty() ? "-" : hears});
    }
    print_table(table);
    if (shown < m.agent_count) std::cout << "... and " << m.agent_count - shown << " more\n";

    const Digraph g = communication_graph(m, m.start_positions());
    std::cout << "\ngraph at t = 0: " << g.edge_count() << " directed links"
              << (m.has_range_links ? " (fixed + range-based)" : " (fixed)") << '\n';
    if (m.agent_count <= kSpectrumLimit) {
      // L = D - A; the report (§2.1): a spanning tree <=> one zero eigenvalue, the rest Re > 0.
      // Sorted by real part, then imaginary; a part below 1e-9 is rounding noise and shown as 0,
      // so a real eigenvalue prints as a real number.
      std::vector<std::complex<double>> eigen = laplacian_eigenvalues(g);
      const auto clean = [](double x) { return std::abs(x) < 1e-9 ? 0.0 : x; };
      for (std::complex<double>& l : eigen) l = {clean(l.real()), clean(l.imag())};
      std::sort(eigen.begin(), eigen.end(), [](const auto& a, const auto& b) {
        return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
      });
      int zeros = 0;
      std::cout << "Laplacian eigenvalues:";
      for (const std::complex<double>& l : eigen) {
        if (std::abs(l) < 1e-9) ++zeros;
        std::cout << ' ' << sig(l.real(), 4);
        if (l.imag() != 0.0)
          std::cout << (l.imag() > 0 ? "+" : "-") << sig(std::abs(l.imag()), 4) << 'i';
      }
      std::cout << "\nzero eigenvalues: " << zeros
                << (has_directed_spanning_tree(g)
                        ? " (the whole graph has a directed spanning tree)"
                        : " (no directed spanning tree of the whole graph)")
                << '\n';
    }
    // The report's assumptions in its order, each with its verdict in words.
    std::vector<const AssumptionCheck*> checks;
    for (const AssumptionCheck& c : m.assumptions) checks.push_back(&c);
    std::stable_sort(checks.begin(), checks.end(), [](const auto* a, const auto* b) {
      return assumption_number(*a) < assumption_number(*b);
    });
    std::cout << "\nassumptions of the report (holds | does not apply: no agent it is about | "
                 "fails, allowed: graph.allow lists it | FAILS):\n";
    std::vector<std::vector<std::string>> rows;
    for (const AssumptionCheck* c : checks) {
      const std::string verdict = !c->applies  ? "does not apply"
                                  : c->holds   ? "holds"
                                  : c->allowed ? "fails, allowed"
                                               : "FAILS";
      std::string first("  ");
      first.append(verdict);
      rows.push_back({first, c->statement});
      rows.push_back({"", c->detail});
    }
    print_table(rows);
    return 0;
  } catch (...) {
    return report_current_exception();  // 2 for bad input, 1 for anything else, one line
  }
}

}  // namespace cohort::cli
