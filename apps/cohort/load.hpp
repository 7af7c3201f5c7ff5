#pragma once
// Shared by the subcommands: scenario loading with --set overrides, and the exit-code policy.

#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "cohort/io/output_dir.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/model.hpp"

namespace cohort::cli {

// Exit codes of every subcommand (README "Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // the run failed, an expectation failed, internal error
inline constexpr int kExitBadInput = 2;  // a scenario, an override or a flag is wrong

// Loads and compiles; throws ScenarioError.
inline Model load_model(const std::string& scenario, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  return compile(load_scenario(scenario, overrides));
}

// Prints "error: <what>" as one line (newlines folded) on stderr.
inline void print_error(const std::string& what) {
  std::string line = what;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << "error: " << line << '\n';
}

// The exit code of the exception in flight, after printing it: 2 for bad input (ScenarioError, an
// output folder that may not be written: OutputError), 1 for anything else (a file that cannot be
// written, std::logic_error, std::bad_alloc), never an abort. Call only inside a catch block.
inline int report_current_exception() {
  try {
    throw;
  } catch (const ScenarioError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const OutputError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return kExitFailed;
  } catch (const std::runtime_error& e) {
    print_error(e.what());
    return kExitFailed;
  } catch (const std::logic_error& e) {
    print_error(std::string("internal error: ") + e.what());
    return kExitFailed;
  } catch (const std::exception& e) {
    print_error(std::string("internal error: ") + e.what());
    return kExitFailed;
  } catch (...) {
    print_error("internal error: an unknown exception");
    return kExitFailed;
  }
}

// Runs a subcommand under the policy: what it returns, or the code of what it throws.
template <class Command>
int guarded(Command&& command) noexcept {
  try {
    return command();
  } catch (...) {
    return report_current_exception();
  }
}

}  // namespace cohort::cli
