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
    for (int i = 0; i < m.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const AgentSpec& a = s.agents[ui];
      std::string hears;
      for (int j : m.fixed_graph.in_neighbours(i)) {
        if (!hears.empty()) hears.append(" ");
        hears.append(m.ids[static_cast<std::size_t>(j)]);
      }
      if (a.comm_range > 0) {
        std::ostringstream range;
        range << (hears.empty() ? "" : " ") << "+range " << a.comm_range << " m";
        hears.append(range.str());
      }
      std::cout << std::setw(10) << a.id << std::setw(9) << to_string(a.role) << std::setw(10)
                << (a.kind.empty() ? "-" : a.kind) << std::setw(12) << to_string(a.control)
                << std::setw(26) << vec_text(m.start_position[ui]) << std::setw(8) << a.radius
                << std::setw(7) << a.u_max << (hears.empty() ? "-" : hears) << '\n';
    }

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
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::cli
