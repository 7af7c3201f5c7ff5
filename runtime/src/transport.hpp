#pragma once
// A thin C++ layer over Cyclone DDS's C API: the domain with its configuration, topics named
// by ROS 2's conventions, QoS profiles, typed readers and writers, a waitset.

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cohort/dds/runtime.hpp"

namespace cohort::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws DdsError when `rc` is a DDS error code (negative).
dds_entity_t check(dds_entity_t rc, const char* what);

// The XML configuration for `net` (empty when CYCLONEDDS_URI is set: Cyclone reads that).
std::string domain_config(const NetworkOptions& net);

// ROS 2 topic names: the `rt/` prefix for topics, names made of letters, digits and '_'.
std::string ros_name(const std::string& id);
std::string agent_topic(const std::string& id, const char* leaf);  // rt/cohort/<id>/<leaf>
inline constexpr const char* kWorldStatusTopic = "rt/cohort/world/status";
inline constexpr const char* kWorldHeartbeatTopic = "rt/cohort/world/heartbeat";

// QoS profiles (docs/distributed.md says why).
enum class Profile {
  kStep,       // reliable, transient-local, keep last `depth`: every step's sample arrives, also
               // for a reader that matched late
  kLatest,     // reliable, transient-local, keep last 1: only the newest matters
  kHeartbeat,  // best effort, volatile, keep last 1, automatic liveliness
  kRosPose,    // reliable, volatile, keep last 10: ROS 2's default profile
};
dds_qos_t* make_qos(Profile profile, int depth = 8);

class Domain {
 public:
  explicit Domain(const NetworkOptions& net);
  ~Domain();
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;
  dds_entity_t participant() const { return participant_; }
  // A topic of type `desc` named `name` (created once per name).
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const std::string& name);

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  std::vector<std::pair<std::string, dds_entity_t>> topics_;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  Writer(Domain& d, const dds_topic_descriptor_t* desc, const std::string& name, Profile p,
         int depth = 8) {
    dds_qos_t* q = make_qos(p, depth);
    w_ = dds_create_writer(d.participant(), d.topic(desc, name), q, nullptr);
    dds_delete_qos(q);
    check(w_, "dds_create_writer");
  }
  void write(const T& sample) {
    check(dds_write(w_, &sample), "dds_write");
    written_.fetch_add(1, std::memory_order_relaxed);
  }
  dds_entity_t entity() const { return w_; }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  // Readers matched now.
  int matched() const {
    dds_publication_matched_status_t s;
    return dds_get_publication_matched_status(w_, &s) == DDS_RETCODE_OK
               ? static_cast<int>(s.current_count)
               : 0;
  }

 private:
  dds_entity_t w_ = 0;
  std::atomic<std::uint64_t> written_{0};
};

template <class T>
class Reader {
 public:
  Reader() = default;
  Reader(Domain& d, const dds_topic_descriptor_t* desc, const std::string& name, Profile p,
         int depth = 8) {
    dds_qos_t* q = make_qos(p, depth);
    r_ = dds_create_reader(d.participant(), d.topic(desc, name), q, nullptr);
    dds_delete_qos(q);
    check(r_, "dds_create_reader");
    cond_ = check(dds_create_readcondition(r_, DDS_ANY_STATE), "dds_create_readcondition");
  }
  // Takes every sample there is, in order, calling f(const T&) on each valid one; returns how
  // many.
  template <class F>
  int take(F&& f) {
    int total = 0;
    while (true) {
      void* samples[32] = {nullptr};
      dds_sample_info_t infos[32];
      const dds_return_t n = dds_take(r_, samples, infos, 32, 32);
      if (n <= 0) break;
      for (dds_return_t k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        f(*static_cast<const T*>(samples[k]));
        ++total;
      }
      dds_return_loan(r_, samples, n);
      if (n < 32) break;
    }
    received_ += static_cast<std::uint64_t>(total);
    return total;
  }
  dds_entity_t entity() const { return r_; }
  dds_entity_t condition() const { return cond_; }
  std::uint64_t received() const { return received_; }

 private:
  dds_entity_t r_ = 0;
  dds_entity_t cond_ = 0;
  std::uint64_t received_ = 0;
};

// Wakes when any attached reader has data, or after the timeout.
class WaitSet {
 public:
  explicit WaitSet(Domain& d);
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;
  template <class T>
  void attach(const Reader<T>& r) {
    check(dds_waitset_attach(ws_, r.condition(), r.condition()), "dds_waitset_attach");
  }
  void wait(double seconds);
  void wake();  // from another thread or a signal handler

 private:
  dds_entity_t ws_ = 0;
};

// Wall clocks.
inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
inline double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Set by SIGINT/SIGTERM (installed by install_stop_handlers); g_stop_signal says which.
extern std::atomic<bool> g_stop;
extern std::atomic<int> g_stop_signal;
void install_stop_handlers();
const char* stop_signal_name();  // "SIGINT", "SIGTERM" for summary.json's reason

}  // namespace cohort::dds
