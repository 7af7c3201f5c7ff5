#pragma once
// How far apart two names are, for the "did you mean" of the scenario loader and the CLI.

#include <cstddef>
#include <string_view>

#include "cohort/export.hpp"

namespace cohort {

// Levenshtein distance: the fewest single-character insertions, deletions and substitutions that
// turn `a` into `b`. O(|a| |b|) time, O(|b|) memory.
COHORT_API std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace cohort
