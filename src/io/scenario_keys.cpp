#include "cohort/io/scenario_keys.hpp"

#include <cmath>

#include "io/scenario_fields.hpp"

namespace cohort {
namespace {

// A bound as the docs write it: powers of ten from 1e4 up as "1eN", everything else as the
// shortest round trip ("1000", "0.5").
std::string doc_number(double x) {
  const double magnitude = std::fabs(x);
  if (magnitude >= 1e4) {
    const double exponent = std::round(std::log10(magnitude));
    if (std::pow(10.0, exponent) == magnitude) {
      return (x < 0 ? "-1e" : "1e") + std::to_string(static_cast<int>(exponent));
    }
  }
  return io::format_number(x);
}

std::string interval(const io::Range& r) {
  return std::string(r.lo_open ? "(" : "[") + doc_number(*r.lo) + ", " + doc_number(*r.hi) +
         (r.hi_open ? ")" : "]");
}

std::vector<std::string> split_choices(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t bar = std::min(text.find('|', begin), text.size());
    out.push_back(text.substr(begin, bar - begin));
    begin = bar + 1;
  }
  return out;
}

template <class Table>
void describe(std::string_view section, const Table& table, std::vector<ScenarioKey>& out) {
  using S = io::TableStruct<Table>;
  for (const auto& f : table) {
    ScenarioKey k;
    k.section = section;
    k.key = f.key;
    k.unit = f.unit;
    k.doc = f.doc;
    k.required = f.required;
    switch (f.type) {
      case io::FieldType::kNumber:
        k.valid = "in " + interval(f.range);
        break;
      case io::FieldType::kInteger:
        k.valid = "integer in " + interval(f.range);
        break;
      case io::FieldType::kVec3:
        k.valid = interval(f.range);
        break;
      case io::FieldType::kBool:
        k.valid = "bool";
        break;
      case io::FieldType::kEnum:
      case io::FieldType::kChoice:
        k.valid = "enum";
        k.choices = split_choices(f.choices());
        break;
      default:
        break;
    }
    // A default only where the table reads the key and the value is not built from others.
    if (f.read && f.write && !f.required && f.type != io::FieldType::kOther) {
      k.default_value = f.write(S{}, f);
    }
    out.push_back(std::move(k));
  }
}

}  // namespace

std::vector<ScenarioKey> scenario_keys() {
  std::vector<ScenarioKey> out;
  describe("", io::kTopFields, out);
  describe("stop", io::kStopFields, out);
  describe("controller", io::kControllerFields, out);
  describe("apf", io::kApfFields, out);
  describe("safety", io::kSafetyFields, out);
  describe("kinds", io::kBodyFields<KindSpec>, out);
  describe("kinds", io::kKindFields, out);
  describe("dynamics", io::kDynamicsFields, out);
  describe("agents", io::kAgentHeadFields, out);
  describe("agents", io::kAgentTailFields, out);
  describe("motion", io::kMotionFields, out);
  describe("obstacles", io::kObstacleFields, out);
  describe("generate", io::kGenerateFields, out);
  describe("scaling", io::kScalingFields, out);
  describe("faults", io::kFaultFields, out);
  describe("resilience", io::kResilienceFields, out);
  describe("mission", io::kMissionFields, out);
  describe("network", io::kNetworkFields, out);
  describe("outages", io::kOutageFields, out);
  describe("asynchrony", io::kAsynchronyFields, out);
  describe("graph", io::kGraphFields, out);
  describe("metrics", io::kMetricsFields, out);
  describe("output", io::kOutputFields, out);
  describe("expect", io::kExpectFields, out);
  return out;
}

}  // namespace cohort
