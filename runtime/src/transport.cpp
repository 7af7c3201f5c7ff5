#include "transport.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <memory>

#include "security.hpp"

namespace cohort::dds {

std::atomic<bool> g_stop{false};
std::atomic<int> g_stop_signal{0};

namespace {
void on_stop(int signal_number) {
  g_stop_signal.store(signal_number);
  g_stop.store(true);
}
}  // namespace

const char* stop_signal_name() {
  switch (g_stop_signal.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(std::string(what) + ": " + dds_strretcode(rc));
  return rc;
}

std::string run_partition(const std::string& run_id) { return "cohort_" + run_id; }

std::string check_run_id(const std::string& id) {
  const bool ok = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  if (ok) return "";
  return "--run-id '" + id + "': expected 1-64 letters, digits, '_' or '-'";
}

std::string domain_config(const NetworkOptions& net) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') return "";
  std::string xml = "<CycloneDDS><Domain id=\"any\"><General><Interfaces>";
  xml += "<NetworkInterface name=\"" + net.iface + "\"/></Interfaces>";
  const bool local = net.iface == "lo";
  // Loopback carries no multicast on Linux: discovery by unicast to the participant ports of
  // 127.0.0.1, which needs a participant index per process (up to 120 per domain and machine).
  if (local) xml += "<AllowMulticast>false</AllowMulticast>";
  xml += "</General><Discovery>";
  // A discovery tag of its own: participants with another tag do not see these even on the same
  // domain and port (how tests running at once stay apart).
  if (const char* tag = std::getenv("COHORT_DDS_TAG"); tag != nullptr && *tag != '\0') {
    xml += "<Tag>" + std::string(tag) + "</Tag>";
  }
  if (local || !net.peers.empty()) {
    xml += "<ParticipantIndex>auto</ParticipantIndex>";
    xml += "<MaxAutoParticipantIndex>119</MaxAutoParticipantIndex><Peers>";
    if (local) xml += "<Peer address=\"127.0.0.1\"/>";
    for (const std::string& p : net.peers) xml += "<Peer address=\"" + p + "\"/>";
    xml += "</Peers>";
  }
  xml += "</Discovery></Domain></CycloneDDS>";
  return xml;
}

std::string ros_name(const std::string& id) {
  std::string out;
  out.reserve(id.size() + 1);
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    out += ok ? c : '_';
  }
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) out.insert(out.begin(), 'a');
  return out;
}

std::string agent_topic(const std::string& id, const char* leaf) {
  return "rt/cohort/" + ros_name(id) + "/" + leaf;
}

dds_qos_t* make_qos(Profile profile, int depth) {
  dds_qos_t* q = dds_create_qos();
  switch (profile) {
    case Profile::kStep:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
      break;
    case Profile::kLatest:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case Profile::kHeartbeat:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(2));
      break;
    case Profile::kRosPose:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
      break;
  }
  return q;
}

Domain::Domain(const NetworkOptions& net, const std::string& user_data,
               const std::string& enclave) {
  if (net.domain < 0 || net.domain > 232) throw DdsError("DDS domain id must be in 0..232");
  if (const std::string bad = check_run_id(net.run_id); !bad.empty()) throw DdsUsageError(bad);
  // DDS Security's governance and permissions name domains 0-230 only.
  if (!net.security.empty() && net.domain > 230) {
    throw DdsUsageError("--security needs a DDS domain id in 0..230 (DDS Security's range), not " +
                        std::to_string(net.domain));
  }
  const std::string xml = domain_config(net);
  const auto id = static_cast<dds_domainid_t>(net.domain);
  if (!xml.empty()) domain_ = check(dds_create_domain(id, xml.c_str()), "dds_create_domain");
  // Owned, so a keystore that set_security refuses (it throws) leaks nothing.
  const std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> pq(dds_create_qos(), dds_delete_qos);
  if (!user_data.empty()) dds_qset_userdata(pq.get(), user_data.data(), user_data.size());
  if (!net.security.empty()) set_security(pq.get(), net.security, enclave);
  participant_ = dds_create_participant(id, pq.get(), nullptr);
  if (participant_ < 0 && !net.security.empty()) {
    throw DdsError("dds_create_participant: " + std::string(dds_strretcode(participant_)) +
                   " (DDS Security refused the keystore " + net.security + " for '" + enclave +
                   "'; is it made by `cohort keys` for this scenario?)");
  }
  check(participant_, "dds_create_participant");
  // Every sample of the run in its own partition.
  const std::string partition = run_partition(net.run_id);
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  publisher_ = dds_create_publisher(participant_, q, nullptr);
  subscriber_ = dds_create_subscriber(participant_, q, nullptr);
  dds_delete_qos(q);
  check(publisher_, "dds_create_publisher");
  check(subscriber_, "dds_create_subscriber");
  ros_publisher_ =
      check(dds_create_publisher(participant_, nullptr, nullptr), "dds_create_publisher");
  ros_subscriber_ =
      check(dds_create_subscriber(participant_, nullptr, nullptr), "dds_create_subscriber");
}

Domain::~Domain() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

dds_entity_t Domain::topic(const dds_topic_descriptor_t* desc, const std::string& name) {
  for (const auto& [n, t] : topics_) {
    if (n == name) return t;
  }
  const dds_entity_t t = check(dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr),
                               "dds_create_topic");
  topics_.emplace_back(name, t);
  return t;
}

WaitSet::WaitSet(Domain& d) {
  ws_ = check(dds_create_waitset(d.participant()), "dds_create_waitset");
}
WaitSet::~WaitSet() { dds_delete(ws_); }

void WaitSet::wait(double seconds) {
  dds_waitset_wait(ws_, nullptr, 0, static_cast<dds_duration_t>(seconds * 1e9));
}

void WaitSet::wake() { dds_waitset_set_trigger(ws_, true); }

}  // namespace cohort::dds
