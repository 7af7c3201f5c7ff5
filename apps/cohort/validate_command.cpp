#include <algorithm>
#include <complex>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cohort/graph/digraph.hpp"
#include "commands.hpp"
#include "load.hpp"

namespace cohort::cli {
namespace {

std::string vec_text(const Vec3& v) {
  std::ostringstream s;
  s << '[' << v.x << ", " << v.y << ", " << v.z << ']';
  return s.str();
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
              << "dt " << s.dt << " s, duration " << s.duration << " s (" << m.steps
              << " steps), seed " << s.seed << '\n'
              << "agents " << m.agent_count << ": " << m.targets << " targets, " << m.leaders
              << " leaders, " << m.followers << " followers; obstacles " << s.obstacles.size()
              << "\n\n";
    std::cout << std::left << std::setw(10) << "id" << std::setw(9) << "role" << std::setw(10)
              << "kind" << std::setw(12) << "control" << std::setw(26) << "start" << std::setw(8)
              << "radius" << std::setw(7) << "u_max"
              << "hears\n";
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
        std::ostringstream range;
        range << (hears.empty() ? "" : " ") << "+range " << m.comm_range[ui] << " m";
        hears.append(range.str());
      }
      const std::string& kind = m.kind_names[m.kind[ui]];
      std::cout << std::setw(10) << m.ids[ui] << std::setw(9) << to_string(a.role) << std::setw(10)
                << (kind.empty() ? "-" : kind) << std::setw(12) << to_string(a.control)
                << std::setw(26) << vec_text(m.start_position[ui]) << std::setw(8) << a.radius
                << std::setw(7) << a.u_max << (hears.empty() ? "-" : hears) << '\n';
    }
    if (shown < m.agent_count) std::cout << "... and " << m.agent_count - shown << " more\n";

    const Digraph g = communication_graph(m, m.start_position);
    std::cout << "\ngraph at t = 0: " << g.edge_count() << " directed links"
              << (m.has_range_links ? " (fixed + range-based)" : " (fixed)") << '\n';
    if (m.agent_count <= kSpectrumLimit) {
      // L = D - A; the report (§2.1): a spanning tree <=> one zero eigenvalue, the rest Re > 0.
      int zeros = 0;
      std::cout << "Laplacian eigenvalues:";
      for (const std::complex<double>& l : laplacian_eigenvalues(g)) {
        if (std::abs(l) < 1e-9) ++zeros;
        std::cout << ' ' << std::setprecision(4) << l.real();
        if (std::abs(l.imag()) > 1e-9) std::cout << (l.imag() > 0 ? "+" : "") << l.imag() << 'i';
      }
      std::cout << "\nzero eigenvalues: " << zeros
                << (has_directed_spanning_tree(g)
                        ? " (the whole graph has a directed spanning tree)"
                        : " (no directed spanning tree of the whole graph)")
                << '\n';
    }
    std::cout << "\nassumptions:\n";
    for (const AssumptionCheck& c : m.assumptions) {
      const char* verdict =
          !c.applies ? "n/a " : (c.holds ? "ok  " : (c.allowed ? "allowed" : "FAIL"));
      std::cout << "  " << std::setw(8) << verdict << c.statement << "\n          " << c.detail
                << '\n';
    }
    return 0;
  } catch (...) {
    return report_current_exception();  // 2 for bad input, 1 for anything else, one line
  }
}

}  // namespace cohort::cli
