// DDS Security: `cohort keys` (a keystore in ROS 2's SROS2 layout, made with the openssl tool)
// and the properties that point Cyclone's security plugins at one enclave of it.
//
//   DIR/public/identity_ca.cert.pem, permissions_ca.cert.pem       the two CAs' certificates
//   DIR/private/identity_ca.key.pem, permissions_ca.key.pem        their keys (0600)
//   DIR/enclaves/governance.xml, governance.p7s                   signed by the permissions CA
//   DIR/enclaves/cohort/<name>/cert.pem, key.pem                  the process's identity
//   DIR/enclaves/cohort/<name>/permissions.xml, permissions.p7s   what it may publish/subscribe
//   DIR/enclaves/cohort/<name>/identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s
//   DIR/cohort_keystore.json                                      what cohort wrote (manifest)
#include "security.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "cohort/error.hpp"
#include "cohort/io/summary.hpp"
#include "common.hpp"
#include "external.hpp"

extern char** environ;

namespace cohort::dds {
namespace fs = std::filesystem;

#ifndef COHORT_DDS_SECURITY_DIR
#define COHORT_DDS_SECURITY_DIR ""
#endif

namespace {

constexpr const char* kManifest = "cohort_keystore.json";
// Subject names: one per enclave, what the permissions' <subject_name> must match.
std::string subject(const std::string& name) { return "CN=cohort_" + name + ",O=cohort"; }

std::string plugin(const char* lib) {
  const std::string dir = COHORT_DDS_SECURITY_DIR;
  return dir.empty() ? std::string(lib) : dir + "/lib" + lib + ".so";
}

void need(const fs::path& p) {
  if (!fs::exists(p)) {
    throw DdsUsageError("--security: " + p.string() +
                        " is missing (make the keystore with `cohort keys DIR SCENARIO`)");
  }
}

}  // namespace

std::string enclave_path(const std::string& name) { return "/cohort/" + name; }

void set_security(dds_qos_t* qos, const std::string& keystore, const std::string& enclave) {
  const fs::path dir = fs::path(keystore) / "enclaves" / "cohort" / enclave;
  if (!fs::is_directory(dir)) {
    throw DdsUsageError("--security " + keystore + ": no enclave " + enclave_path(enclave) + " (" +
                        dir.string() + "); make it with `cohort keys " + keystore + " SCENARIO`");
  }
  const auto file = [&](const char* leaf) {
    const fs::path p = fs::absolute(dir / leaf);
    need(p);
    return "file:" + p.string();
  };
  dds_qset_prop(qos, "dds.sec.auth.library.path", plugin("dds_security_auth").c_str());
  dds_qset_prop(qos, "dds.sec.auth.library.init", "init_authentication");
  dds_qset_prop(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file("identity_ca.cert.pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file("cert.pem").c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file("key.pem").c_str());
  dds_qset_prop(qos, "dds.sec.crypto.library.path", plugin("dds_security_crypto").c_str());
  dds_qset_prop(qos, "dds.sec.crypto.library.init", "init_crypto");
  dds_qset_prop(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.access.library.path", plugin("dds_security_ac").c_str());
  dds_qset_prop(qos, "dds.sec.access.library.init", "init_access_control");
  dds_qset_prop(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file("permissions_ca.cert.pem").c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file("governance.p7s").c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file("permissions.p7s").c_str());
}

namespace {

// Runs `openssl args...`; its output goes to `log`. Throws with the log's tail on failure.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{"openssl"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(all.size() + 1);
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "openssl", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    throw std::runtime_error("cannot run openssl (" + std::string(std::strerror(rc)) +
                             "): install Debian's openssl package");
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream f(log);
    std::stringstream text;
    text << f.rdbuf();
    throw std::runtime_error("openssl " + args.front() + " failed: " + text.str());
  }
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

// The DDS Security governance: no unauthenticated participant joins; discovery, liveliness and
// every topic's data encrypted and authenticated; reads and writes checked against each
// participant's permissions.
std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string topics_xml(const std::vector<std::string>& topics) {
  std::string x = "<topics>";
  for (const std::string& t : topics) x += "<topic>" + t + "</topic>";
  return x + "</topics>";
}

// One grant: `name` may publish `pub` and subscribe `sub` in any run's partition (cohort_*), and
// publish `ros_pub` and subscribe `ros_sub` in the default partition (ROS 2's), on any domain.
std::string permissions_xml(const std::string& name, const std::vector<std::string>& pub,
                            const std::vector<std::string>& sub,
                            const std::vector<std::string>& ros_pub,
                            const std::vector<std::string>& ros_sub) {
  const std::string partitions = "<partitions><partition>cohort_*</partition></partitions>";
  std::string x = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" +
                  name + R"(">
      <subject_name>)" +
                  subject(name) + R"(</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2120-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
)";
  if (!pub.empty()) x += "        <publish>" + topics_xml(pub) + partitions + "</publish>\n";
  if (!ros_pub.empty()) x += "        <publish>" + topics_xml(ros_pub) + "</publish>\n";
  if (!sub.empty()) x += "        <subscribe>" + topics_xml(sub) + partitions + "</subscribe>\n";
  if (!ros_sub.empty()) x += "        <subscribe>" + topics_xml(ros_sub) + "</subscribe>\n";
  x += R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return x;
}

struct Enclave {
  std::string name;
  std::vector<std::string> publish, subscribe;
  // In the default partition (ROS 2's): the poses, /clock, /tf, and what an external agent's
  // outside controller and the world exchange.
  std::vector<std::string> ros_publish, ros_subscribe;
};

}  // namespace

int run_keys(const KeysOptions& options) {
  try {
    const fs::path dir = options.dir;
    // A user's files are theirs: write only into nothing, an empty folder, or our own keystore.
    if (fs::exists(dir)) {
      if (!fs::is_directory(dir)) {
        std::cerr << "error: keys: " << dir.string() << " is a file, not a keystore folder\n";
        return 2;
      }
      if (!fs::is_empty(dir) && !fs::exists(dir / kManifest)) {
        std::cerr << "error: keys: " << dir.string() << " is not empty and was not written by "
                  << "`cohort keys` (no " << kManifest << "); give a new or empty folder\n";
        return 2;
      }
    }
    // Who gets an enclave: the world, launch (it listens to the world's clock), every agent.
    std::vector<Enclave> enclaves;
    enclaves.push_back({"launch", {}, {kWorldStatusTopic}, {}, {}});
    std::string scenario_name;
    if (!options.common.scenario.empty()) {
      const Model model = load(options.common);
      scenario_name = model.spec.name;
      // The world also writes ROS 2's /clock and /tf, in the default partition.
      Enclave world{"world", {"rt/cohort/world/*"}, {}, {"rt/clock", "rt/tf"}, {}};
      const std::vector<std::uint8_t> external = external_agents(model);
      for (int i = 0; i < model.agent_count; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const std::string& id = model.ids[ui];
        if (external[ui] != 0) {
          // Decided outside cohort (a ROS 2 node): its controller and the world talk in the
          // default partition, where ROS 2 does, and it may write only this agent's own topics.
          world.ros_publish.push_back(agent_topic(id, "sensors"));
          world.ros_subscribe.push_back(agent_topic(id, "command"));
          enclaves.push_back(
              {ros_name(id),
               {},
               {},
               {agent_topic(id, "command"), agent_topic(id, "state"), agent_topic(id, "pose")},
               {agent_topic(id, "sensors")}});
          continue;
        }
        world.publish.push_back(agent_topic(id, "sensors"));
        world.subscribe.push_back(agent_topic(id, "command"));
        world.subscribe.push_back(agent_topic(id, "heartbeat"));
        // An agent writes what it says about itself, never its sensors (the world's).
        Enclave a{
            ros_name(id),
            {agent_topic(id, "state"), agent_topic(id, "command"), agent_topic(id, "heartbeat")},
            {agent_topic(id, "sensors"), kWorldStatusTopic},
            {agent_topic(id, "pose")},
            {}};
        for (int j : possible_senders(model, i)) {
          a.subscribe.push_back(agent_topic(model.ids[static_cast<std::size_t>(j)], "state"));
        }
        enclaves.push_back(std::move(a));
      }
      enclaves.insert(enclaves.begin(), std::move(world));
    }

    fs::create_directories(dir / "public");
    fs::create_directories(dir / "private");
    fs::create_directories(dir / "enclaves" / "cohort");
    fs::permissions(dir / "private", fs::perms::owner_all, fs::perm_options::replace);
    const fs::path log = dir / "private" / "openssl.log";
    const fs::path id_key = dir / "private" / "identity_ca.key.pem";
    const fs::path id_cert = dir / "public" / "identity_ca.cert.pem";
    const fs::path perm_key = dir / "private" / "permissions_ca.key.pem";
    const fs::path perm_cert = dir / "public" / "permissions_ca.cert.pem";
    const auto new_key = [&](const fs::path& key) {
      openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out",
               key.string()},
              log);
      fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write,
                      fs::perm_options::replace);
    };
    // The two CAs, kept when this keystore has them already (enclaves are added to them).
    const auto ca = [&](const fs::path& key, const fs::path& cert, const char* cn) {
      if (fs::exists(key) && fs::exists(cert)) return;
      new_key(key);
      openssl({"req", "-x509", "-new", "-key", key.string(), "-out", cert.string(), "-days",
               "36500", "-sha256", "-subj", std::string("/CN=") + cn + "/O=cohort"},
              log);
    };
    ca(id_key, id_cert, "cohort identity CA");
    ca(perm_key, perm_cert, "cohort permissions CA");
    const auto sign = [&](const fs::path& xml, const fs::path& p7s) {
      openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer",
               perm_cert.string(), "-inkey", perm_key.string()},
              log);
    };
    const fs::path gov_xml = dir / "enclaves" / "governance.xml";
    const fs::path gov_p7s = dir / "enclaves" / "governance.p7s";
    write_file(gov_xml, governance_xml());
    sign(gov_xml, gov_p7s);

    // Serial numbers: one more than any certificate issued so far.
    const fs::path serial_file = dir / "private" / "serial";
    long serial = 1;
    if (std::ifstream f(serial_file); f) f >> serial;
    Json names = Json::array();
    for (const Enclave& e : enclaves) {
      const fs::path ed = dir / "enclaves" / "cohort" / e.name;
      fs::create_directories(ed);
      new_key(ed / "key.pem");
      const fs::path csr = dir / "private" / "request.csr";
      openssl({"req", "-new", "-key", (ed / "key.pem").string(), "-out", csr.string(), "-subj",
               "/CN=cohort_" + e.name + "/O=cohort"},
              log);
      openssl({"x509", "-req", "-in", csr.string(), "-CA", id_cert.string(), "-CAkey",
               id_key.string(), "-set_serial", std::to_string(++serial), "-days", "36500",
               "-sha256", "-out", (ed / "cert.pem").string()},
              log);
      fs::remove(csr);
      write_file(ed / "permissions.xml",
                 permissions_xml(e.name, e.publish, e.subscribe, e.ros_publish, e.ros_subscribe));
      sign(ed / "permissions.xml", ed / "permissions.p7s");
      fs::copy_file(id_cert, ed / "identity_ca.cert.pem", fs::copy_options::overwrite_existing);
      fs::copy_file(perm_cert, ed / "permissions_ca.cert.pem",
                    fs::copy_options::overwrite_existing);
      fs::copy_file(gov_p7s, ed / "governance.p7s", fs::copy_options::overwrite_existing);
      names.push_back(enclave_path(e.name));
    }
    write_file(serial_file, std::to_string(serial) + "\n");
    fs::remove(log);
    // The manifest: this folder is cohort's, so a later `cohort keys` may add to it.
    Json manifest{{"written_by", "cohort keys"}, {"enclaves", Json::array()}};
    if (std::ifstream f(dir / kManifest); f) {
      try {
        manifest = Json::parse(f);
      } catch (const std::exception&) {
      }
    }
    std::set<std::string> all;
    for (const auto& n : manifest.value("enclaves", Json::array()))
      all.insert(n.get<std::string>());
    for (const auto& n : names) all.insert(n.get<std::string>());
    manifest["enclaves"] = all;
    write_file(dir / kManifest, manifest.dump(2) + "\n");
    if (!options.quiet) {
      std::cout << "keys: " << names.size() << " enclaves in " << dir.string()
                << (scenario_name.empty() ? "" : " for " + scenario_name)
                << " (identity CA and permissions CA in public/, their keys in private/)\n";
    }
    return 0;
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: keys: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace cohort::dds
