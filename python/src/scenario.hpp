#pragma once
// The Python Scenario: a loaded and compiled scenario, shared by every Simulation made from it.

#include <memory>

#include "cohort/model.hpp"

namespace cohort::python {

struct PyScenario {
  std::shared_ptr<const Model> model;  // never null; immutable
};

}  // namespace cohort::python
