#pragma once
// Name tables of the spec enums, shared by to_string (spec.cpp), the loader and the resolved-YAML
// writer so that what is written is exactly what is read.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "cohort/spec.hpp"

namespace cohort::io {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// One overload per enum; the argument only selects the table.
std::span<const EnumName<Role>> enum_names(Role);
std::span<const EnumName<ControlLaw>> enum_names(ControlLaw);
std::span<const EnumName<Switching>> enum_names(Switching);
std::span<const EnumName<DynamicsType>> enum_names(DynamicsType);
std::span<const EnumName<PathType>> enum_names(PathType);
std::span<const EnumName<ObstacleShape>> enum_names(ObstacleShape);
std::span<const EnumName<FaultMode>> enum_names(FaultMode);
std::span<const EnumName<SafetyFilter>> enum_names(SafetyFilter);
std::span<const EnumName<SafetyInfeasible>> enum_names(SafetyInfeasible);

template <class E>
std::optional<E> enum_from_string(std::string_view text) {
  for (const auto& entry : enum_names(E{})) {
    if (text == entry.name) return entry.value;
  }
  return std::nullopt;
}

// "a|b|c", for messages.
template <class E>
std::string enum_choices() {
  std::string out;
  for (const auto& entry : enum_names(E{})) {
    if (!out.empty()) out += '|';
    out += entry.name;
  }
  return out;
}

}  // namespace cohort::io
