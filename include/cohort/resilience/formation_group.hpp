#pragma once
// What a member of a formation works out for itself each step from its heartbeat table and its
// group's configuration (Algorithm 1; SPEC "Resilience"): who is alive, who leads, which slot it
// holds, and the slot scaled for a narrow passage (10)-(11). Every member computes the same answer
// from the same table, so no one has to be told.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cohort/agent/params.hpp"
#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// A formation: its reference agent (leader or virtual target) and the agents holding slots
// around it. The group's make-up is configuration every member knows; which members are alive
// each one learns from the heartbeats it hears (Algorithm 1, SPEC "Reconfiguration").
struct COHORT_API FormationGroup {
  std::vector<int> members;    // agent indices: [0] the reference, then the slot holders ascending
  std::vector<Vec3> original;  // [members] their offsets h as configured (reference: 0), m
  const AgentParams* reference = nullptr;  // the reference's own record (its motion, for election)
  const ResilienceSpec* resilience = nullptr;
  const ScalingSpec* scaling = nullptr;
  bool heartbeats = false;  // members gossip heartbeat tables
  double radius = 0.0;      // m: the largest |h| of its slots (how far it reaches behind)
  // The member index of agent `index`, or -1.
  int member_of(int index) const;
};

// Members whose heartbeat is no older than `timeout` at time t (bit k = member k).
COHORT_API std::uint64_t alive_members(std::span<const double> table, double t, double timeout);

// The acting leader: the reference (member 0) while alive; otherwise, with election, the live
// member of lowest index; otherwise still member 0.
COHORT_API int acting_leader(std::uint64_t alive, bool elect);

// Offsets of the live followers (every live member except `leader`) relative to the leader:
// their configured slots shifted to the leader's, or, when followers were lost and the
// redundancy set has a formation for the count that remains, that formation's slots assigned by
// minimum total travel from the configured slots (Hungarian). `slots[k]` is for member k; dead
// members and the leader get 0. Returns true when the redundancy formation is in use.
COHORT_API bool assign_slots(const FormationGroup& group, std::uint64_t alive, int leader,
                             std::vector<Vec3>& slots);

// The most members a group that gossips heartbeats has (compile): only such a group's live set
// changes, so only it is ever reassigned inside the step.
inline constexpr std::size_t kMaxGossipMembers = 64;

// The same into `slots` (at least members.size() entries; the rest untouched) without the heap
// when at most kMaxGossipMembers followers remain (the step's case: its working memory, ~36 KiB,
// is on the stack); a larger group falls back to the heap.
bool assign_slots(const FormationGroup& group, std::uint64_t alive, int leader,
                  std::span<Vec3> slots);

// (10)-(11) in the heading frame: the component of h across `heading` (rad, in x-y) scaled by s.
COHORT_API Vec3 scale_across(const Vec3& h, double s, double heading);

// Half-width across `heading` of a set of offsets: max |h . n|.
COHORT_API double half_width_across(std::span<const Vec3> offsets, double heading);

}  // namespace cohort
