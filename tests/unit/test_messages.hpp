#pragma once
// Shared by the controller tests: a message as agent `sender` would send it.

#include "cohort/agent.hpp"

namespace cohort::test {

inline Message msg(int sender, Role role, ControlLaw law, Vec3 p, Vec3 h = {}) {
  Message m;
  m.sender = sender;
  m.role = role;
  m.control = law;
  m.position = p;
  m.offset = h;
  return m;
}

}  // namespace cohort::test
