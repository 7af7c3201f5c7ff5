#pragma once
// Errors a caller can cause (bad scenario, bad override, bad usage). Numerical trouble inside a
// step is never thrown: it is clamped and counted in the metrics (see metrics/).

#include <stdexcept>
#include <string>

#include "cohort/export.hpp"

namespace cohort {

// Where in a scenario a value came from: file (or "--set KEY=VALUE"), 1-based line and column,
// and the dotted key path ("agents[2].radius"). line == 0 means "not from a file position".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;
};

// A scenario that cannot be used as written. what() reads "file:line:col: key: message".
class COHORT_API ScenarioError : public std::runtime_error {
 public:
  ScenarioError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace cohort
