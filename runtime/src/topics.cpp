// `cohort topics`: listens to DDS discovery (the DCPSPublication built-in topic) and lists every
// topic published on the domain with its type, and the ROS 2 names they stand for: what
// `ros2 topic list -t` would show of a cohort run.
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "common.hpp"

namespace cohort::dds {
namespace {

// rt/cohort/L1/pose -> /cohort/L1/pose; anything without the rt/ prefix is no ROS topic.
std::string ros_topic(const std::string& dds) {
  return dds.rfind("rt/", 0) == 0 ? dds.substr(2) : "";
}

// geometry_msgs::msg::dds_::PoseStamped_ -> geometry_msgs/msg/PoseStamped.
std::string ros_type(const std::string& dds) {
  const std::string mid = "::msg::dds_::";
  const auto at = dds.find(mid);
  if (at == std::string::npos || dds.empty() || dds.back() != '_') return "";
  return dds.substr(0, at) + "/msg/" +
         dds.substr(at + mid.size(), dds.size() - at - mid.size() - 1);
}

// The DDS name of a pose topic given as ROS 2 spells it (/cohort/L1/pose) or as DDS does
// (rt/cohort/L1/pose).
std::string dds_topic(const std::string& name) {
  if (name.rfind("rt/", 0) == 0) return name;
  if (!name.empty() && name.front() == '/') return "rt" + name;
  return "rt/" + name;
}

}  // namespace

int run_topics(const TopicsOptions& options) {
  install_stop_handlers();
  try {
    Domain domain(options.network);
    const std::string echo_topic = options.echo.empty() ? "" : dds_topic(options.echo);
    const dds_entity_t reader =
        check(dds_create_reader(domain.participant(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr,
                                nullptr),
              "dds_create_reader(DCPSPublication)");
    std::unique_ptr<Reader<PoseStampedMsg>> echo;
    if (!options.echo.empty()) {
      echo = std::make_unique<Reader<PoseStampedMsg>>(
          domain, &geometry_msgs_msg_dds__PoseStamped__desc, echo_topic, Profile::kRosPose);
    }
    std::set<std::pair<std::string, std::string>> seen;
    long echoed = 0;
    const double until = mono_s() + options.seconds;
    while (!g_stop.load() && mono_s() < until) {
      void* samples[64] = {nullptr};
      dds_sample_info_t infos[64];
      const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
      for (dds_return_t k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[k]);
        seen.emplace(e->topic_name, e->type_name);
      }
      if (n > 0) dds_return_loan(reader, samples, n);
      if (echo) {
        echo->take([&echoed](const PoseStampedMsg& p) {
          ++echoed;
          std::printf("pose %d.%09u %s %.17g %.17g %.17g\n", p.header.stamp.sec,
                      p.header.stamp.nanosec, p.header.frame_id, p.pose.position.x,
                      p.pose.position.y, p.pose.position.z);
        });
      }
      if (n < 64) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    for (const auto& [topic, type] : seen) {
      std::cout << topic << ' ' << type;
      const std::string rt = ros_topic(topic), rtype = ros_type(type);
      if (!rt.empty() && !rtype.empty()) std::cout << "  ros2: " << rt << ' ' << rtype;
      std::cout << '\n';
    }
    // An echo that heard nothing says why it might be: no such topic, another type, or no
    // publisher on this domain.
    if (echo && echoed == 0) {
      std::cout.flush();
      std::string type;
      for (const auto& [topic, t] : seen) {
        if (topic == echo_topic) type = t;
      }
      std::cerr << "cohort topics: no samples on " << echo_topic << " in " << options.seconds
                << " s: ";
      if (type.empty()) {
        std::cerr << "nobody publishes it on domain " << options.network.domain
                  << (seen.empty() ? " (no topics at all: is a run going, on this domain and "
                                     "interface?)"
                                   : " (the topics seen are listed above)");
      } else if (ros_type(type) != "geometry_msgs/msg/PoseStamped") {
        std::cerr << "it is a " << (ros_type(type).empty() ? type : ros_type(type))
                  << " topic; --echo reads pose topics (/cohort/ID/pose)";
      } else {
        std::cerr << "it is published but no sample arrived (the run may have ended; listen "
                     "longer with --seconds)";
      }
      std::cerr << '\n';
      return 1;
    }
    return 0;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::dds
