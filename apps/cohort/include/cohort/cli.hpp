#pragma once
// The cohort command line as a library (CMake target cohort::cli): a project that registers its
// own control laws (cohort/control/law.hpp) gets the whole `cohort` CLI -- run, sweep, bench,
// validate, list, laws, plot, and world/agent/launch where the DDS runtime is built -- that knows
// them:
//
//   int main(int argc, char** argv) {
//     cohort::register_law(my_law());
//     return cohort::cli::main(argc, argv);
//   }
//
// `launch` starts one process per agent from this same executable, so a registered law runs in
// every one of them.

namespace cohort::cli {

// Parses argv and runs one subcommand. Returns the process exit code: 0 done, 1 a failed run or
// expectation, 2 bad input or usage (one line on stderr), 130 interrupted. Never throws.
int main(int argc, char** argv) noexcept;

}  // namespace cohort::cli
