#include "ros_clock_tf.hpp"

#include <cmath>

#include "codec.hpp"
#include "rosgraph_msgs.h"
#include "tf2_msgs.h"

namespace cohort::dds {
namespace {

dds_entity_t make_writer(Domain& domain, const dds_topic_descriptor_t* desc, const char* name,
                         int depth) {
  // Reliable and volatile, as ROS 2 publishes /clock (rosbag2, simulators) and /tf (tf2_ros's
  // broadcaster, keep last 100). A reliable writer also matches best-effort readers, such as
  // rclcpp's own /clock subscription (ClockQoS).
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_entity_t w =
      dds_create_writer(domain.participant(), domain.topic(desc, name), q, nullptr);
  dds_delete_qos(q);
  return check(w, "dds_create_writer");
}

}  // namespace

RosClockTf::RosClockTf(Domain& domain, const Model& model)
    : clock_(make_writer(domain, &rosgraph_msgs_msg_dds__Clock__desc, kClockTopic, 1)),
      tf_(make_writer(domain, &tf2_msgs_msg_dds__TFMessage__desc, kTfTopic, 100)),
      frames_(model.ids.to_vector()),
      transforms_(model.ids.size()) {
  static char world_frame[] = "world";
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    geometry_msgs_msg_dds__TransformStamped_& tr = transforms_[i];
    tr.header.frame_id = world_frame;
    tr.child_frame_id = frames_[i].data();
    tr.transform.rotation = {0.0, 0.0, 0.0, 1.0};
  }
}

RosClockTf::~RosClockTf() {
  dds_delete(tf_);
  dds_delete(clock_);
}

void RosClockTf::publish(const State& s) {
  const builtin_interfaces_msg_dds__Time_ stamp = ros_time(s.t);
  rosgraph_msgs_msg_dds__Clock_ clock{};
  clock.clock = stamp;
  check(dds_write(clock_, &clock), "dds_write rt/clock");

  for (std::size_t i = 0; i < transforms_.size(); ++i) {
    geometry_msgs_msg_dds__TransformStamped_& tr = transforms_[i];
    tr.header.stamp = stamp;
    const Vec3& p = s.position[i];
    tr.transform.translation = {p.x, p.y, p.z};
    // Yaw about z (the heading a unicycle turns; 0 for point agents), as a unit quaternion.
    const double half = 0.5 * s.heading[i];
    tr.transform.rotation = {0.0, 0.0, std::sin(half), std::cos(half)};
  }
  tf2_msgs_msg_dds__TFMessage_ tf{};
  tf.transforms._maximum = tf.transforms._length = static_cast<std::uint32_t>(transforms_.size());
  tf.transforms._buffer = transforms_.empty() ? nullptr : transforms_.data();
  tf.transforms._release = false;
  check(dds_write(tf_, &tf), "dds_write rt/tf");
  written_ += 2;
}

}  // namespace cohort::dds
