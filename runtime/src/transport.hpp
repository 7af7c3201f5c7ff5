#pragma once
// A thin C++ layer over Cyclone DDS's C API: the domain with its configuration, topics named
// by ROS 2's conventions, QoS profiles, typed readers and writers, a waitset.

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cohort/dds/runtime.hpp"

namespace cohort::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// What the user gave cannot be used (a run id, a keystore, a domain): exit 2.
class DdsUsageError : public DdsError {
 public:
  using DdsError::DdsError;
};

// Throws DdsError when `rc` is a DDS error code (negative).
dds_entity_t check(dds_entity_t rc, const char* what);

// The XML configuration for `net` (empty when CYCLONEDDS_URI is set: Cyclone reads that).
std::string domain_config(const NetworkOptions& net);

// The DDS partition a run's samples travel in: two runs on one domain never exchange a sample.
std::string run_partition(const std::string& run_id);
// A run id is 1-64 letters, digits, '_' or '-'; the message when `id` is none, else "".
std::string check_run_id(const std::string& id);

// Samples dropped before use, by why (docs/security.md): what the sender could not have
// produced, or what a process that does not own the topic wrote.
struct Rejections {
  std::uint64_t foreign_writer = 0;  // a second writer on a topic that one process owns
  std::uint64_t wrong_sender = 0;    // the sample's sender is not the topic's owner
  std::uint64_t non_finite = 0;      // a NaN or infinity in a number
  std::uint64_t future_step = 0;     // a step beyond what the sender could have reached
  std::uint64_t inconsistent = 0;    // stamp not its step's, |u| above u_max, a view never sent
  std::uint64_t total() const {
    return foreign_writer + wrong_sender + non_finite + future_step + inconsistent;
  }
  Rejections& operator+=(const Rejections& o) {
    foreign_writer += o.foreign_writer;
    wrong_sender += o.wrong_sender;
    non_finite += o.non_finite;
    future_step += o.future_step;
    inconsistent += o.inconsistent;
    return *this;
  }
};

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

// Where a topic's samples travel: the run's partition (cohort's own control loop), or the default
// partition, where ROS 2 reads and writes (rmw_cyclonedds and rmw_fastrtps set none): the poses,
// and what an outside controller of an `external` agent reads and writes.
enum class Partition { kRun, kDefault };
inline Partition partition_of(Profile p, Partition asked) {
  return p == Profile::kRosPose ? Partition::kDefault : asked;
}

// One participant on the run's domain, with a publisher and a subscriber in the run's
// partition. `user_data` goes into the participant's USER_DATA (how a world finds another world
// on its domain); `enclave` names its identity in the keystore `net.security` (when set).
class Domain {
 public:
  explicit Domain(const NetworkOptions& net, const std::string& user_data = "",
                  const std::string& enclave = "");
  ~Domain();
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;
  dds_entity_t participant() const { return participant_; }
  dds_entity_t publisher() const { return publisher_; }
  dds_entity_t subscriber() const { return subscriber_; }
  // In the default partition, where ROS 2 reads and writes (rmw_cyclonedds sets no partition):
  // for the ROS 2 profile's topics (the poses), which no cohort process reads.
  dds_entity_t ros_publisher() const { return ros_publisher_; }
  dds_entity_t ros_subscriber() const { return ros_subscriber_; }
  // A topic of type `desc` named `name` (created once per name).
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const std::string& name);

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  dds_entity_t ros_publisher_ = 0;
  dds_entity_t ros_subscriber_ = 0;
  std::vector<std::pair<std::string, dds_entity_t>> topics_;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  Writer(Domain& d, const dds_topic_descriptor_t* desc, const std::string& name, Profile p,
         int depth = 8, Partition part = Partition::kRun) {
    // The topic first: it throws when the permissions refuse it, before any QoS is made.
    const dds_entity_t topic = d.topic(desc, name);
    dds_qos_t* q = make_qos(p, depth);
    w_ = dds_create_writer(
        partition_of(p, part) == Partition::kDefault ? d.ros_publisher() : d.publisher(), topic, q,
        nullptr);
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
         int depth = 8, Partition part = Partition::kRun) {
    const dds_entity_t topic = d.topic(desc, name);  // throws before any QoS is made
    dds_qos_t* q = make_qos(p, depth);
    // A reader keeps every sample until it is taken (the take loops keep what they need): on a
    // keyless topic every writer shares one history, so with `keep last` a flood from a second
    // writer would push the owner's samples out before they are read.
    if (p != Profile::kRosPose) dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    r_ = dds_create_reader(
        partition_of(p, part) == Partition::kDefault ? d.ros_subscriber() : d.subscriber(), topic,
        q, nullptr);
    dds_delete_qos(q);
    check(r_, "dds_create_reader");
    cond_ = check(dds_create_readcondition(r_, DDS_ANY_STATE), "dds_create_readcondition");
  }
  // Takes every sample there is, in order, calling f(const T&) on each valid one; returns how
  // many. Every topic has one writer, its owner's, pinned by its writer handle (its GUID): any
  // other writer's samples are dropped and counted (foreign()), never handed to f. When f returns
  // bool (the sample passed the receiver's checks, checks.hpp), the owner is the first writer
  // with a sample that passed, so a process that writes first but writes what the owner could not
  // have written does not take the topic over; when f returns void, the first writer heard.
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
        const dds_instance_handle_t writer = infos[k].publication_handle;
        if (owner_ != 0 && writer != owner_) {
          ++foreign_;
          continue;
        }
        const T& sample = *static_cast<const T*>(samples[k]);
        bool passed = true;
        if constexpr (std::is_same_v<std::invoke_result_t<F&, const T&>, bool>) {
          passed = f(sample);
        } else {
          f(sample);
        }
        if (passed && owner_ == 0) owner_ = writer;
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
  std::uint64_t foreign() const { return foreign_; }  // samples of another writer, dropped

 private:
  dds_entity_t r_ = 0;
  dds_entity_t cond_ = 0;
  std::uint64_t received_ = 0;
  dds_instance_handle_t owner_ = 0;  // the writer that owns the topic (the first one heard)
  std::uint64_t foreign_ = 0;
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
