#pragma once
// DDS Security (docs/security.md): the keystore `cohort keys` writes (ROS 2's SROS2 layout) and
// the participant properties that make Cyclone's authentication, access control and
// cryptography plugins use one enclave of it.

#include <dds/dds.h>

#include <string>

namespace cohort::dds {

// The enclave of a process in the keystore: "/cohort/world", "/cohort/launch" or
// "/cohort/<topic name of the agent>" (the folder enclaves/cohort/<name>/).
std::string enclave_path(const std::string& name);

// Sets the DDS Security properties on a participant's QoS: the identity certificate and key of
// `enclave` (a name as for enclave_path), both CAs, the signed governance and permissions.
// Throws DdsError naming the file when the keystore lacks one.
void set_security(dds_qos_t* qos, const std::string& keystore, const std::string& enclave);

}  // namespace cohort::dds
