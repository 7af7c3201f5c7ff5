#pragma once
// The cohort command line as a library (CMake target cohort::cli): a project that registers its
// own control laws (cohort/control/law.hpp) gets the whole `cohort` CLI -- run, sweep, bench,
// validate, list, laws, plot, and world/agent/launch where the DDS runtime is built -- that knows
// them:
//
//   int main(int argc, char** argv) { return cohort::cli::main(argc, argv, {my_law()}); }
//
// `launch` starts one process per agent from this same executable, so a registered law runs in
// every one of them.

#include <vector>

#include "cohort/control/law.hpp"

namespace cohort::cli {

// Parses argv and runs one subcommand. Returns the process exit code: 0 done, 1 a failed run or
// expectation, 2 bad input or usage (one line on stderr), 130 interrupted. Never throws.
int main(int argc, char** argv) noexcept;

// The same, after registering `laws` (register_law) inside the same guard: a law the registry
// refuses (a name taken, a default outside its range) is one line on stderr and exit 1, not an
// exception escaping the user's main.
int main(int argc, char** argv, std::vector<Law> laws) noexcept;

}  // namespace cohort::cli
