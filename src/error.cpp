#include "cohort/error.hpp"

namespace cohort {
namespace {

std::string format(const SourceLocation& where, const std::string& message) {
  // Built with append() only: GCC 12 warns falsely (-Wrestrict) on chained operator+ here.
  std::string out;
  out.append(where.file.empty() ? "<scenario>" : where.file);
  if (where.line > 0) {
    out.append(":").append(std::to_string(where.line));
    out.append(":").append(std::to_string(where.column));
  }
  out.append(": ");
  if (!where.key.empty()) out.append(where.key).append(": ");
  out.append(message);
  return out;
}

}  // namespace

ScenarioError::ScenarioError(SourceLocation where, const std::string& message)
    : std::runtime_error(format(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace cohort
