#pragma once
// The CLI's subcommands; each is a thin layer over the library and returns the process exit code:
// 0 done, 1 an expectation failed (run --check) or the run failed, 2 bad input or usage.

#include <string>
#include <vector>

namespace cohort::cli {

inline constexpr const char* kDefaultScenario = "formation_containment_sine";

struct RunOptions {
  std::string scenario = kDefaultScenario;
  std::string out_dir;  // "" = out/<scenario name>
  std::vector<std::string> overrides;
  bool check = false;
  bool quiet = false;
};

int list_scenarios();
int validate_scenario(const std::string& scenario, const std::vector<std::string>& overrides);
int run_scenario(const RunOptions& options);

}  // namespace cohort::cli
