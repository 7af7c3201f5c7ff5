// What goes on the wire, checked without ROS 2: the type names ROS 2's DDS mapping expects, and
// a PoseStamped_ serialised by Cyclone to exactly the bytes of ROS 2's geometry_msgs/PoseStamped
// in plain CDR (XCDR1, little endian, as rmw_cyclonedds_cpp writes it); the codec round trip of
// the library's Message.
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "checks.hpp"
#include "codec.hpp"
#include "transport.hpp"

namespace cohort::dds {
namespace {

TEST(Wire, TypeNamesFollowTheRos2Mapping) {
  EXPECT_STREQ(geometry_msgs_msg_dds__PoseStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(cohort_msgs_msg_dds__AgentState__desc.m_typename,
               "cohort_msgs::msg::dds_::AgentState_");
  EXPECT_STREQ(cohort_msgs_msg_dds__SensorView__desc.m_typename,
               "cohort_msgs::msg::dds_::SensorView_");
  EXPECT_STREQ(cohort_msgs_msg_dds__Command__desc.m_typename, "cohort_msgs::msg::dds_::Command_");
  EXPECT_STREQ(cohort_msgs_msg_dds__Heartbeat__desc.m_typename,
               "cohort_msgs::msg::dds_::Heartbeat_");
  EXPECT_EQ(agent_topic("L1", "pose"), "rt/cohort/L1/pose");
  EXPECT_EQ(agent_topic("s0.L1", "state"), "rt/cohort/s0_L1/state");
  EXPECT_EQ(agent_topic("7", "state"), "rt/cohort/a7/state");
}

void put(std::vector<unsigned char>& out, const void* p, std::size_t n, std::size_t align) {
  // CDR alignment is relative to the start of the payload, after the 4-byte encapsulation header.
  while ((out.size() - 4) % align != 0) out.push_back(0);
  const auto* b = static_cast<const unsigned char*>(p);
  out.insert(out.end(), b, b + n);
}

TEST(Wire, PoseStampedIsRos2sCdr) {
  ::setenv("COHORT_DDS_TAG", "cohort-wire-test", 1);
  NetworkOptions net;
  net.domain = 201;
  Domain d(net);
  const std::string topic = "rt/cohort/wire_test/pose";
  Reader<PoseStampedMsg> reader(d, &geometry_msgs_msg_dds__PoseStamped__desc, topic,
                                Profile::kRosPose);
  Writer<PoseStampedMsg> writer(d, &geometry_msgs_msg_dds__PoseStamped__desc, topic,
                                Profile::kRosPose);
  PoseStampedMsg m{};
  m.header.stamp = {12, 345000000};
  char frame[] = "world";
  m.header.frame_id = frame;
  m.pose.position = {1.5, -2.25, 0.125};
  m.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  writer.write(m);

  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  dds_return_t n = 0;
  for (int k = 0; k < 200 && n <= 0; ++k) {
    n = dds_takecdr(reader.entity(), &sd, 1, &info, DDS_ANY_STATE);
    if (n <= 0) dds_sleepfor(DDS_MSECS(10));
  }
  ASSERT_EQ(n, 1);
  const std::uint32_t size = ddsi_serdata_size(sd);
  std::vector<unsigned char> got(size);
  ddsi_serdata_to_ser(sd, 0, size, got.data());
  ddsi_serdata_unref(sd);

  // ROS 2: builtin_interfaces/Time {int32 sec, uint32 nanosec}, string frame_id, Pose {Point
  // {x, y, z}, Quaternion {x, y, z, w}} (float64 each), CDR_LE encapsulation.
  std::vector<unsigned char> want{0x00, 0x01, 0x00, 0x00};
  const std::int32_t sec = 12;
  const std::uint32_t nsec = 345000000, len = 6;
  put(want, &sec, 4, 4);
  put(want, &nsec, 4, 4);
  put(want, &len, 4, 4);
  put(want, "world", 6, 1);
  for (double v : {1.5, -2.25, 0.125, 0.0, 0.0, 0.0, 1.0}) put(want, &v, 8, 8);
  // Cyclone may pad the payload to a multiple of 4 (the encapsulation options say how much).
  ASSERT_GE(got.size(), want.size());
  EXPECT_EQ(0, std::memcmp(got.data(), want.data(), want.size()));
  for (std::size_t k = want.size(); k < got.size(); ++k) EXPECT_EQ(got[k], 0);
}

// A reader pins its topic's writer. With a check (f returns bool): the first writer whose sample
// passes, so one that writes first but implausibly does not take the topic over. Without: the
// first writer heard.
TEST(Transport, ReaderPinsTheFirstWriterWithAPlausibleSample) {
  ::setenv("COHORT_DDS_TAG", ("cohort-wire-pin-" + std::to_string(::getpid())).c_str(), 1);
  NetworkOptions net;
  net.domain = 201;
  Domain d(net);
  const std::string topic = "rt/cohort/wire_test/heartbeat";
  const auto* desc = &cohort_msgs_msg_dds__Heartbeat__desc;
  Reader<HeartbeatMsg> checked(d, desc, topic, Profile::kLatest);
  Reader<HeartbeatMsg> unchecked(d, desc, topic, Profile::kLatest);
  Writer<HeartbeatMsg> rogue(d, desc, topic, Profile::kLatest);
  Writer<HeartbeatMsg> owner(d, desc, topic, Profile::kLatest);
  HeartbeatMsg h{};
  h.sender = 7;  // first, but it names someone else: fails the check
  h.seq = 1;
  rogue.write(h);
  h.sender = 1;  // the owner's
  h.seq = 2;
  owner.write(h);
  h.seq = 3;  // plausible now, but another writer's
  rogue.write(h);
  std::vector<std::uint32_t> used, seen;
  for (int k = 0; k < 200; ++k) {
    checked.take([&](const HeartbeatMsg& m) {
      if (m.sender != 1) return false;
      used.push_back(m.seq);
      return true;
    });
    unchecked.take([&](const HeartbeatMsg& m) { seen.push_back(m.seq); });
    if (checked.received() + checked.foreign() >= 3 &&
        unchecked.received() + unchecked.foreign() >= 3)
      break;
    dds_sleepfor(DDS_MSECS(10));
  }
  EXPECT_EQ(used, (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(checked.received(), 2U);  // the rogue's first (checked, failed) and the owner's
  EXPECT_EQ(checked.foreign(), 1U);   // the rogue's plausible one came from another writer
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{1, 3}));  // unchecked: the first writer heard owns it
  EXPECT_EQ(unchecked.foreign(), 1U);
}

TEST(Wire, MessageRoundTrip) {
  Message m;
  m.sender = 4;
  m.role = Role::kLeader;
  m.control = ControlLaw::kFormation;
  m.position = {1.0 / 3.0, -2.0, 1e-300};
  m.velocity = {0.1, 0.2, 0.3};
  m.offset = {2, -2, 0};
  m.stamp = 12.34;
  m.scale = 0.75;
  m.scale_heading = 1.0;
  m.scale_stamp = 3.0;
  std::vector<double> table{1.0, 2.5, -1e300};
  m.heartbeats = table;
  const AgentStateMsg msg = to_msg(17, m);
  const StateRecord r = from_msg(msg);
  EXPECT_EQ(r.step, 17);
  EXPECT_EQ(r.message.sender, 4);
  EXPECT_EQ(r.message.role, Role::kLeader);
  EXPECT_EQ(r.message.control, ControlLaw::kFormation);
  EXPECT_EQ(0, std::memcmp(&r.message.position, &m.position, sizeof(Vec3)));
  EXPECT_EQ(r.message.scale, 0.75);
  ASSERT_EQ(r.message.heartbeats.size(), 3u);
  EXPECT_EQ(r.message.heartbeats[2], -1e300);
  StateRecord copy = r;
  EXPECT_EQ(copy.message.heartbeats.data(), copy.heartbeats.data());  // owns its table
}

// The checks of docs/security.md on hand-built samples: what a sender could have produced
// passes, each way of forging one fails for its own reason.
AgentStateMsg good_state() {
  AgentStateMsg m{};
  m.sender = 3;
  m.step = 40;
  m.stamp = 40 * 0.05;  // t = step dt, as the world computes it
  m.position = {1.0, 2.0, 0.0};
  m.scale = 1.0;
  m.scale_stamp = -1.0;
  return m;
}

TEST(Checks, StateFromItsOwnerAtItsStepPasses) {
  EXPECT_EQ(check_state(good_state(), 3, 40, 2, 0.05), Verdict::kOk);
  // Up to `margin` steps ahead of the receiver's view (the world may be a step ahead of it).
  EXPECT_EQ(check_state(good_state(), 3, 38, 2, 0.05), Verdict::kOk);
}

TEST(Checks, ForgedStatesFailEachForItsReason) {
  AgentStateMsg m = good_state();
  m.sender = 4;  // on 3's topic
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kWrongSender);
  m = good_state();
  m.position.y = std::nan("");
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kNonFinite);
  m = good_state();
  double table[2] = {0.5, HUGE_VAL};
  m.heartbeats._buffer = table;
  m.heartbeats._length = m.heartbeats._maximum = 2;
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kNonFinite);
  m = good_state();
  EXPECT_EQ(check_state(m, 3, 37, 2, 0.05), Verdict::kFutureStep);  // 3 steps ahead of the view
  m.step = 1000000000;
  m.stamp = static_cast<double>(m.step) * 0.05;
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kFutureStep);
  m = good_state();
  m.step = -1;
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kFutureStep);
  m = good_state();
  m.stamp += 0.05;  // the time of another step
  EXPECT_EQ(check_state(m, 3, 40, 2, 0.05), Verdict::kInconsistent);
}

TEST(Checks, ViewsAreForTheirAgentAtTheirStepsTime) {
  SensorViewMsg v{};
  v.agent = 2;
  v.step = 10;
  v.t = 10 * 0.01;
  EXPECT_EQ(check_view(v, 2, 0.01), Verdict::kOk);
  EXPECT_EQ(check_view(v, 1, 0.01), Verdict::kWrongSender);
  v.t = 0.2;
  EXPECT_EQ(check_view(v, 2, 0.01), Verdict::kInconsistent);
  v.t = 10 * 0.01;
  v.velocity.z = -HUGE_VAL;
  EXPECT_EQ(check_view(v, 2, 0.01), Verdict::kNonFinite);
}

TEST(Checks, CommandsMustAnswerAViewWithinUMax) {
  const SentView sent{7, 1000, 1500};  // step 7's view went out at 1000 ns and again at 1500 ns
  CommandMsg c{};
  c.agent = 5;
  c.step = 7;
  c.u = {0.6, 0.8, 0.0};  // |u| = 1 = u_max
  c.view_sent_ns = 1500;
  EXPECT_EQ(check_command(c, 5, 7, 1.0, sent), Verdict::kOk);
  c.view_sent_ns = 1000;
  EXPECT_EQ(check_command(c, 5, 7, 1.0, sent), Verdict::kOk);
  // Running free, an older step's command still passes while its view is on record.
  EXPECT_EQ(check_command(c, 5, 9, 1.0, sent), Verdict::kOk);
  CommandMsg f = c;
  f.agent = 4;
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kWrongSender);
  f = c;
  f.u.x = 600.0;  // 40 m out of the hull in a few steps
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kInconsistent);
  f = c;
  f.xi_sq = std::nan("");
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kNonFinite);
  f = c;
  f.step = 8;  // a step the world has not reached
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kFutureStep);
  f = c;
  f.view_sent_ns = 1200000;  // a view never sent
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kInconsistent);
  f = c;
  f.view_sent_ns = 999;
  EXPECT_EQ(check_command(f, 5, 7, 1.0, sent), Verdict::kInconsistent);
  f = c;
  EXPECT_EQ(check_command(f, 5, 7, 1.0, SentView{263, 1000, 1500}), Verdict::kInconsistent)
      << "the slot holds another step's views";
  Rejections r;
  EXPECT_FALSE(tally(Verdict::kInconsistent, r));
  EXPECT_FALSE(tally(Verdict::kFutureStep, r));
  EXPECT_TRUE(tally(Verdict::kOk, r));
  EXPECT_EQ(r.inconsistent, 1u);
  EXPECT_EQ(r.future_step, 1u);
  EXPECT_EQ(r.total(), 2u);
}

TEST(Topics, RunIdsAndPartitions) {
  EXPECT_EQ(run_partition("412c336a4b6d6273"), "cohort_412c336a4b6d6273");
  EXPECT_EQ(check_run_id("rogue-state_1"), "");
  EXPECT_NE(check_run_id(""), "");
  EXPECT_NE(check_run_id("a b"), "");
  EXPECT_NE(check_run_id("cohort_*"), "") << "a wildcard would match every run's partition";
  EXPECT_NE(check_run_id(std::string(65, 'a')), "");
  // The one mapping from ids to topic names: F-1 and F_1 collide, which load() refuses.
  EXPECT_EQ(ros_name("F-1"), ros_name("F_1"));
  EXPECT_EQ(ros_name("1x"), "a1x");
}
}  // namespace
}  // namespace cohort::dds
