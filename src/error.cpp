#include "cohort/error.hpp"

namespace cohort {
namespace {

std::string format(const SourceLocation& where, const std::string& message) {
  std::string out = where.file.empty() ? std::string("<scenario>") : where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
  out += ": ";
  if (!where.key.empty()) out += where.key + ": ";
  return out + message;
}

}  // namespace

ScenarioError::ScenarioError(SourceLocation where, const std::string& message)
    : std::runtime_error(format(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace cohort
