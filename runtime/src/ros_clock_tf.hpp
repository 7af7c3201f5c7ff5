#pragma once
// What ROS 2 tools need to follow a run: the simulated time on rt/clock
// (rosgraph_msgs/msg/Clock, read by nodes with use_sim_time) and every agent's pose on rt/tf
// (tf2_msgs/msg/TFMessage, parent frame `world`, child frame the agent's id: rviz2's TF display).
// The world publishes both once per step, from the state it records (docs/distributed.md).

#include <dds/dds.h>

#include <string>
#include <vector>

#include "cohort/model.hpp"
#include "cohort/state.hpp"
#include "geometry_msgs.h"
#include "transport.hpp"

namespace cohort::dds {

inline constexpr const char* kClockTopic = "rt/clock";
inline constexpr const char* kTfTopic = "rt/tf";

class RosClockTf {
 public:
  RosClockTf(Domain& domain, const Model& model);
  ~RosClockTf();
  RosClockTf(const RosClockTf&) = delete;
  RosClockTf& operator=(const RosClockTf&) = delete;
  // The clock at s.t and one transform per agent at s.position (the row trajectory.csv gets).
  void publish(const State& s);
  std::uint64_t written() const { return written_; }

 private:
  dds_entity_t clock_ = 0;
  dds_entity_t tf_ = 0;
  std::vector<std::string> frames_;                                   // child frame ids, [agents]
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms_;  // [agents], reused
  std::uint64_t written_ = 0;
};

}  // namespace cohort::dds
