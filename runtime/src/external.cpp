#include "external.hpp"

namespace cohort::dds {

std::vector<std::uint8_t> external_agents(const Model& model) {
  std::vector<std::uint8_t> out(model.ids.size(), 0);
  // Generated agents (`generate:`) have no spec of their own and are never external.
  for (const AgentSpec& a : model.spec.agents) {
    if (!a.external) continue;
    for (std::size_t i = 0; i < model.ids.size(); ++i) {
      if (model.ids[i] == a.id) out[i] = 1;
    }
  }
  return out;
}

Profile command_profile(bool external, Profile own) { return external ? Profile::kRosPose : own; }

int matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t s;
  return dds_get_subscription_matched_status(reader, &s) == DDS_RETCODE_OK
             ? static_cast<int>(s.current_count)
             : 0;
}

}  // namespace cohort::dds
