#include "cohort/agent/params.hpp"

namespace cohort {

const ControlProfile& default_profile() {
  static const ControlProfile kDefault{};
  return kDefault;
}

}  // namespace cohort
