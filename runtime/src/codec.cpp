#include "codec.hpp"

#include <cmath>
#include <cstring>

namespace cohort::dds {
namespace {

Vec3 vec(const geometry_msgs_msg_dds__Vector3_& v) { return {v.x, v.y, v.z}; }
Vec3 vec(const geometry_msgs_msg_dds__Point_& v) { return {v.x, v.y, v.z}; }
geometry_msgs_msg_dds__Vector3_ v3(const Vec3& v) { return {v.x, v.y, v.z}; }
geometry_msgs_msg_dds__Point_ pt(const Vec3& v) { return {v.x, v.y, v.z}; }

template <class Seq, class T>
void point_to(Seq& seq, std::vector<T>& v) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : v.data();
  seq._release = false;
}

}  // namespace

StateRecord& StateRecord::operator=(const StateRecord& o) {
  if (this == &o) return *this;
  step = o.step;
  message = o.message;
  heartbeats = o.heartbeats;
  message.heartbeats = std::span<const double>(heartbeats.data(), heartbeats.size());
  return *this;
}

StateRecord from_msg(const AgentStateMsg& m) {
  StateRecord r;
  r.step = m.step;
  Message& msg = r.message;
  msg.sender = m.sender;
  msg.role = static_cast<Role>(m.role);
  msg.control = static_cast<ControlLaw>(m.control);
  msg.position = vec(m.position);
  msg.velocity = vec(m.velocity);
  msg.offset = vec(m.offset);
  msg.stamp = m.stamp;
  msg.scale = m.scale;
  msg.scale_heading = m.scale_heading;
  msg.scale_stamp = m.scale_stamp;
  r.heartbeats.assign(m.heartbeats._buffer, m.heartbeats._buffer + m.heartbeats._length);
  msg.heartbeats = std::span<const double>(r.heartbeats.data(), r.heartbeats.size());
  return r;
}

AgentStateMsg to_msg(std::int64_t step, const Message& message) {
  AgentStateMsg m{};
  m.step = step;
  m.sender = message.sender;
  m.role = static_cast<std::uint8_t>(message.role);
  m.control = static_cast<std::uint8_t>(message.control);
  m.position = pt(message.position);
  m.velocity = v3(message.velocity);
  m.offset = v3(message.offset);
  m.stamp = message.stamp;
  m.scale = message.scale;
  m.scale_heading = message.scale_heading;
  m.scale_stamp = message.scale_stamp;
  m.heartbeats._maximum = m.heartbeats._length =
      static_cast<std::uint32_t>(message.heartbeats.size());
  m.heartbeats._buffer = const_cast<double*>(message.heartbeats.data());
  m.heartbeats._release = false;
  return m;
}

ViewRecord from_msg(const SensorViewMsg& m) {
  ViewRecord v;
  v.step = m.step;
  v.t = m.t;
  v.agent = m.agent;
  v.alive = m.alive;
  v.position = vec(m.position);
  v.velocity = vec(m.velocity);
  v.obstacles.reserve(m.obstacles._length);
  for (std::uint32_t k = 0; k < m.obstacles._length; ++k) {
    const auto& o = m.obstacles._buffer[k];
    v.obstacles.push_back({o.obstacle, o.distance, vec(o.normal), o.speed});
  }
  v.agents.reserve(m.agents._length);
  for (std::uint32_t k = 0; k < m.agents._length; ++k) {
    const auto& a = m.agents._buffer[k];
    v.agents.push_back({a.index, vec(a.position), a.radius, a.speed, a.shares_barrier});
  }
  v.corridor = {m.corridor_left, m.corridor_right, m.corridor_constrained};
  v.senders.assign(m.senders._buffer, m.senders._buffer + m.senders._length);
  v.sent_ns = m.sent_ns;
  return v;
}

SensorViewMsg to_msg(const ViewRecord& v, ViewScratch& s) {
  SensorViewMsg m{};
  m.step = v.step;
  m.t = v.t;
  m.agent = v.agent;
  m.alive = v.alive;
  m.position = pt(v.position);
  m.velocity = v3(v.velocity);
  s.obstacles.clear();
  for (const SensedObstacle& o : v.obstacles)
    s.obstacles.push_back({o.obstacle, o.distance, v3(o.normal), o.speed});
  s.agents.clear();
  for (const SensedAgent& a : v.agents) {
    s.agents.push_back({a.index, pt(a.position), a.radius, a.speed, a.shares_barrier});
  }
  s.senders.assign(v.senders.begin(), v.senders.end());
  point_to(m.obstacles, s.obstacles);
  point_to(m.agents, s.agents);
  point_to(m.senders, s.senders);
  m.corridor_left = v.corridor.left;
  m.corridor_right = v.corridor.right;
  m.corridor_constrained = v.corridor.constrained;
  m.sent_ns = v.sent_ns;
  return m;
}

AgentMemory memory_from_bytes(const dds_sequence_octet& bytes, const AgentMemory& fallback) {
  if (bytes._length != sizeof(AgentMemory)) return fallback;
  AgentMemory m;
  std::memcpy(&m, bytes._buffer, sizeof(AgentMemory));
  return m;
}

builtin_interfaces_msg_dds__Time_ ros_time(double seconds) {
  const double whole = std::floor(seconds);
  const long long nanosec = std::llround((seconds - whole) * 1e9);
  // A fraction that rounds up to a whole second carries into `sec` (t = 2.9999999996 is 3 s).
  const long long carry = nanosec / 1000000000;
  return {static_cast<std::int32_t>(whole) + static_cast<std::int32_t>(carry),
          static_cast<std::uint32_t>(nanosec % 1000000000)};
}

}  // namespace cohort::dds
