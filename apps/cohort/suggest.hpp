#pragma once
// What to say when the command line is wrong: the nearest subcommand or option by edit distance,
// and `--set KEY=VALUE` for a scenario key written as an option (`run --seed 3`).

#include <CLI/CLI.hpp>
#include <string>

namespace cohort::cli {

// The line to print for a parse error of `app` on argv, e.g. "unknown command 'runn'; did you
// mean run?" or "--seed is not an option of run; to set the scenario's seed write --set seed=3";
// "" when there is nothing better to say than CLI11's own message.
std::string usage_hint(const CLI::App& app, int argc, const char* const* argv);

}  // namespace cohort::cli
