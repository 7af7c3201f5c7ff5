#pragma once
// Between the library's types (include/cohort/agent.hpp) and the IDL's (dds/idl/*.idl). Every
// number crosses as the same IEEE double (CDR carries the bits), so a lockstep run decides on
// exactly the inputs the simulator gives.

#include <cstdint>
#include <vector>

#include "cohort/agent.hpp"
#include "cohort_msgs.h"
#include "geometry_msgs.h"

namespace cohort::dds {

using AgentStateMsg = cohort_msgs_msg_dds__AgentState_;
using SensorViewMsg = cohort_msgs_msg_dds__SensorView_;
using CommandMsg = cohort_msgs_msg_dds__Command_;
using HeartbeatMsg = cohort_msgs_msg_dds__Heartbeat_;
using WorldStatusMsg = cohort_msgs_msg_dds__WorldStatus_;
using PoseStampedMsg = geometry_msgs_msg_dds__PoseStamped_;

// A state message received and copied out of DDS's buffers.
struct StateRecord {
  std::int64_t step = -1;
  Message message;  // its heartbeats span points into `heartbeats`
  std::vector<double> heartbeats;
  StateRecord() = default;
  StateRecord(const StateRecord& o) { *this = o; }
  StateRecord& operator=(const StateRecord& o);
};
StateRecord from_msg(const AgentStateMsg& m);
// `m`'s heartbeats point at message.heartbeats' storage: valid while that is.
AgentStateMsg to_msg(std::int64_t step, const Message& message);

// A sensor view, owned.
struct ViewRecord {
  std::int64_t step = -1;
  double t = 0.0;
  int agent = 0;
  bool alive = true;
  Vec3 position, velocity;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> agents;
  CorridorReading corridor;
  std::vector<int> senders;
  std::int64_t sent_ns = 0;
};
ViewRecord from_msg(const SensorViewMsg& m);
// The message for `v`, pointing into `v`'s vectors (and `scratch` for the converted elements).
struct ViewScratch {
  std::vector<cohort_msgs_msg_dds__SensedObstacle_> obstacles;
  std::vector<cohort_msgs_msg_dds__SensedAgent_> agents;
  std::vector<std::int32_t> senders;
};
SensorViewMsg to_msg(const ViewRecord& v, ViewScratch& scratch);

// The agent's memory as opaque bytes (the world's record only; both ends run the same build).
static_assert(std::is_trivially_copyable_v<AgentMemory>);
AgentMemory memory_from_bytes(const dds_sequence_octet& bytes, const AgentMemory& fallback);

// Time_ from seconds.
builtin_interfaces_msg_dds__Time_ ros_time(double seconds);

}  // namespace cohort::dds
