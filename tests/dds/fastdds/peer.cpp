// A Fast DDS participant that does what a ROS 2 node would with a cohort run
// (tests/dds/fastdds_test.sh): it reads agents' poses and states, rt/clock and rt/tf with the QoS
// a ROS 2 subscriber uses, and drives external agents (`external: true`) by answering each of
// their sensor views with a command. Types from fastddsgen -typeros2 (tests/dds/fastdds/).
//
//   cohort_fastdds_peer --domain D --partition P --out FILE [--listen ID]...
//                       [--drive ID=UX,UY,UZ]... [--seconds S] [--type-information]
//
// FILE gets one line per sample (numbers with 17 significant digits):
//   pose ID SEC NANOSEC FRAME X Y Z       state ID STEP X Y Z       clock SEC NANOSEC
//   tf PARENT CHILD SEC NANOSEC X Y Z     command ID STEP
// Exits 0 once the world says the run is done (after a short drain), 1 when it did not within
// S seconds (naming each topic that never matched a writer), 2 on bad usage.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cohort_msgs/msg/AgentStatePubSubTypes.h"
#include "cohort_msgs/msg/CommandPubSubTypes.h"
#include "cohort_msgs/msg/SensorViewPubSubTypes.h"
#include "cohort_msgs/msg/WorldStatusPubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

struct Drive {
  std::string id;
  double u[3] = {0.0, 0.0, 0.0};
  fdds::DataWriter* commands = nullptr;
};

// One reader and what to do with each sample it takes.
struct Listener {
  std::string topic;
  fdds::DataReader* reader = nullptr;
  std::function<bool(fdds::DataReader*)> take_one;  // false: nothing more to take
};

// The ROS 2 name of an agent id, as the runtime makes topic names (runtime/src/transport.cpp).
std::string ros_name(const std::string& id) {
  std::string out;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    out += ok ? c : '_';
  }
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) out.insert(out.begin(), 'a');
  return out;
}

int usage(const char* why) {
  std::fprintf(
      stderr,
      "error: %s\nusage: cohort_fastdds_peer --domain D --partition P --out FILE [--listen ID]... "
      "[--drive ID=UX,UY,UZ]... [--seconds S] [--type-information]\n",
      why);
  return 2;
}

// ROS 2's default subscription profile (rmw_qos_profile_default): reliable, volatile, keep
// last `depth`.
fdds::DataReaderQos ros_reader_qos(int depth) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 60.0;
  bool type_information = false;
  std::string out_path;
  std::string partition;
  std::vector<std::string> listen;
  std::vector<Drive> drives;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const bool has_value = a + 1 < argc;
    if (arg == "--type-information") {
      type_information = true;
    } else if (!has_value) {
      return usage(("missing value after " + arg).c_str());
    } else if (arg == "--domain") {
      domain = std::atoi(argv[++a]);
    } else if (arg == "--partition") {
      partition = argv[++a];
    } else if (arg == "--seconds") {
      seconds = std::atof(argv[++a]);
    } else if (arg == "--out") {
      out_path = argv[++a];
    } else if (arg == "--listen") {
      listen.emplace_back(argv[++a]);
    } else if (arg == "--drive") {
      const std::string spec = argv[++a];
      Drive d;
      const auto eq = spec.find('=');
      if (eq == std::string::npos ||
          std::sscanf(spec.c_str() + eq + 1, "%lf,%lf,%lf", &d.u[0], &d.u[1], &d.u[2]) != 3) {
        return usage(("--drive takes ID=UX,UY,UZ, got " + spec).c_str());
      }
      d.id = spec.substr(0, eq);
      drives.push_back(d);
    } else {
      return usage(("unknown option " + arg).c_str());
    }
  }
  if (domain < 0 || domain > 232) return usage("--domain takes 0-232");
  if (out_path.empty()) return usage("--out is required");
  if (partition.empty()) return usage("--partition is required (cohort_<run id>)");
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) return usage(("cannot write " + out_path).c_str());

  // The participant: UDP on loopback only, and unicast discovery to the participant ports of
  // 127.0.0.1 (the RTPS port mapping, 7400 + 250 domain + 10 + 2 index), which is where cohort's
  // processes listen on loopback (indices 0-119, docs/distributed.md).
  fdds::DomainParticipantQos pqos;
  pqos.name("cohort_fastdds_peer");
  pqos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  pqos.transport().user_transports.push_back(udp);
  for (int index = 0; index < 120; ++index) {
    Locator_t peer;
    IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = static_cast<std::uint32_t>(7400 + 250 * domain + 10 + 2 * index);
    pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  fdds::DomainParticipant* participant =
      fdds::DomainParticipantFactory::get_instance()->create_participant(domain, pqos);
  if (participant == nullptr) {
    std::fprintf(stderr, "error: cannot create a Fast DDS participant on domain %d\n", domain);
    return 1;
  }
  // What ROS 2 sees (poses, /clock, /tf, an external agent's sensors and command) is in the
  // default partition; cohort's own control loop (states, the world's status) in the run's
  // partition, which a ROS 2 node joins through its middleware's XML profile.
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::SubscriberQos run_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  run_qos.partition().push_back(partition.c_str());
  fdds::Subscriber* run_subscriber = participant->create_subscriber(run_qos);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);

  // Fast DDS 2.x fills in XTypes type information of its own, which Cyclone DDS 0.10 can reject
  // ("invalid TYPE_INFORMATION") and then never match this reader or writer: off unless asked.
  const auto type = [&](fdds::TopicDataType* t) {
    fdds::TypeSupport support(t);
    support->auto_fill_type_information(type_information);
    support->auto_fill_type_object(type_information);
    support.register_type(participant);
    return support.get_type_name();
  };
  const std::string pose_type = type(new geometry_msgs::msg::PoseStampedPubSubType());
  const std::string state_type = type(new cohort_msgs::msg::AgentStatePubSubType());
  const std::string clock_type = type(new rosgraph_msgs::msg::ClockPubSubType());
  const std::string tf_type = type(new tf2_msgs::msg::TFMessagePubSubType());
  const std::string status_type = type(new cohort_msgs::msg::WorldStatusPubSubType());
  const std::string view_type = type(new cohort_msgs::msg::SensorViewPubSubType());
  const std::string command_type = type(new cohort_msgs::msg::CommandPubSubType());

  std::vector<Listener> listeners;
  const auto subscribe = [&](const std::string& name, const std::string& type_name,
                             const fdds::DataReaderQos& q, bool in_run) {
    fdds::Topic* topic = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    return (in_run ? run_subscriber : subscriber)->create_datareader(topic, q);
  };
  const auto add = [&](const std::string& name, const std::string& type_name,
                       const fdds::DataReaderQos& q, std::function<bool(fdds::DataReader*)> f,
                       bool in_run = false) {
    listeners.push_back({name, subscribe(name, type_name, q, in_run), std::move(f)});
  };

  // Poses and states with ROS 2's default profile, as `ros2 topic echo` would.
  for (const std::string& id : listen) {
    const std::string base = "rt/cohort/" + ros_name(id) + "/";
    add(base + "pose", pose_type, ros_reader_qos(10), [out, id](fdds::DataReader* r) {
      geometry_msgs::msg::PoseStamped m;
      fdds::SampleInfo info;
      if (r->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) return false;
      if (!info.valid_data) return true;
      const auto& p = m.pose().position();
      std::fprintf(out, "pose %s %d %u %s %.17g %.17g %.17g\n", id.c_str(),
                   m.header().stamp().sec(), m.header().stamp().nanosec(),
                   m.header().frame_id().c_str(), p.x(), p.y(), p.z());
      return true;
    });
    add(
        base + "state", state_type, ros_reader_qos(10),
        [out, id](fdds::DataReader* r) {
          cohort_msgs::msg::AgentState m;
          fdds::SampleInfo info;
          if (r->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) return false;
          if (!info.valid_data) return true;
          std::fprintf(out, "state %s %lld %.17g %.17g %.17g\n", id.c_str(),
                       static_cast<long long>(m.step()), m.position().x(), m.position().y(),
                       m.position().z());
          return true;
        },
        true);
  }
  // rt/clock as rclcpp's time source reads it (ClockQoS: best effort, keep last 1).
  fdds::DataReaderQos clock_qos = ros_reader_qos(1);
  clock_qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  add("rt/clock", clock_type, clock_qos, [out](fdds::DataReader* r) {
    rosgraph_msgs::msg::Clock m;
    fdds::SampleInfo info;
    if (r->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) return false;
    if (info.valid_data) std::fprintf(out, "clock %d %u\n", m.clock().sec(), m.clock().nanosec());
    return true;
  });
  // rt/tf as tf2_ros's listener reads it (reliable, volatile, keep last 100).
  add("rt/tf", tf_type, ros_reader_qos(100), [out](fdds::DataReader* r) {
    tf2_msgs::msg::TFMessage m;
    fdds::SampleInfo info;
    if (r->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) return false;
    if (!info.valid_data) return true;
    for (const geometry_msgs::msg::TransformStamped& t : m.transforms()) {
      const auto& p = t.transform().translation();
      std::fprintf(out, "tf %s %s %d %u %.17g %.17g %.17g\n", t.header().frame_id().c_str(),
                   t.child_frame_id().c_str(), t.header().stamp().sec(),
                   t.header().stamp().nanosec(), p.x(), p.y(), p.z());
    }
    return true;
  });
  // The world's status, to know when the run is over (transient-local: the newest on matching).
  bool done = false;
  fdds::DataReaderQos status_qos = ros_reader_qos(1);
  status_qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  add(
      "rt/cohort/world/status", status_type, status_qos,
      [&done](fdds::DataReader* r) {
        cohort_msgs::msg::WorldStatus m;
        fdds::SampleInfo info;
        if (r->take_next_sample(&m, &info) != ReturnCode_t::RETCODE_OK) return false;
        if (info.valid_data && m.done()) done = true;
        return true;
      },
      true);

  // External agents: each view (transient-local, so a view written before this reader matched
  // still arrives) answered by a command for its step, on ROS 2's default publisher profile.
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 10;
  fdds::DataReaderQos view_qos = ros_reader_qos(1);
  view_qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  for (Drive& d : drives) {
    const std::string base = "rt/cohort/" + ros_name(d.id) + "/";
    Drive* dp = &d;
    add(base + "sensors", view_type, view_qos, [out, dp](fdds::DataReader* r) {
      cohort_msgs::msg::SensorView v;
      fdds::SampleInfo info;
      if (r->take_next_sample(&v, &info) != ReturnCode_t::RETCODE_OK) return false;
      if (!info.valid_data || !v.alive() || dp->commands == nullptr) return true;
      cohort_msgs::msg::Command c;
      c.step(v.step());
      c.agent(v.agent());
      c.u().x(dp->u[0]);
      c.u().y(dp->u[1]);
      c.u().z(dp->u[2]);
      c.view_sent_ns(v.sent_ns());
      dp->commands->write(&c);
      std::fprintf(out, "command %s %lld\n", dp->id.c_str(), static_cast<long long>(v.step()));
      return true;
    });
  }
  for (const Listener& l : listeners) {
    if (l.reader == nullptr) {
      std::fprintf(stderr, "error: cannot create a reader of %s\n", l.topic.c_str());
      return 1;
    }
  }

  // Poll until the world is done, then drain what is still in flight.
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // The command writers come last, once every reader has matched a writer: the world steps only
  // once an external agent's command topic is matched, so nothing it publishes is missed then.
  const auto all_matched = [&] {
    for (const Listener& l : listeners) {
      fdds::SubscriptionMatchedStatus m;
      l.reader->get_subscription_matched_status(m);
      if (m.current_count == 0) return false;
    }
    return true;
  };
  bool commanding = drives.empty();
  double done_at = -1.0;
  while (elapsed() < seconds) {
    if (!commanding && all_matched()) {
      for (Drive& d : drives) {
        fdds::Topic* topic = participant->create_topic("rt/cohort/" + ros_name(d.id) + "/command",
                                                       command_type, fdds::TOPIC_QOS_DEFAULT);
        d.commands = publisher->create_datawriter(topic, wq);
        if (d.commands == nullptr) {
          std::fprintf(stderr, "error: cannot create a writer of rt/cohort/%s/command\n",
                       ros_name(d.id).c_str());
          return 1;
        }
      }
      commanding = true;
    }
    bool any = false;
    for (const Listener& l : listeners) {
      while (l.take_one(l.reader)) any = true;
    }
    if (done && done_at < 0.0) done_at = elapsed();
    if (done_at >= 0.0 && elapsed() - done_at > 0.5) break;
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  std::fclose(out);
  int status = 0;
  if (!done) {
    std::fprintf(stderr, "error: the world did not finish within %g s\n", seconds);
    status = 1;
  }
  // A topic that never matched a writer: nobody published it, or (Fast DDS 2.x type
  // information) the other side dropped this endpoint.
  for (const Listener& l : listeners) {
    fdds::SubscriptionMatchedStatus m;
    l.reader->get_subscription_matched_status(m);
    if (m.total_count == 0) {
      std::fprintf(
          stderr, "error: %s: no writer ever matched%s\n", l.topic.c_str(),
          type_information ? " (with --type-information: Cyclone may have rejected it)" : "");
      status = 1;
    }
  }
  for (const Drive& d : drives) {
    fdds::PublicationMatchedStatus m;
    if (d.commands != nullptr) d.commands->get_publication_matched_status(m);
    if (m.total_count == 0) {
      std::fprintf(stderr, "error: rt/cohort/%s/command: no reader ever matched\n",
                   ros_name(d.id).c_str());
      status = 1;
    }
  }
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return status;
}
