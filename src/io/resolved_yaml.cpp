// ScenarioSpec -> YAML with every value written out, from the field tables
// (io/scenario_fields.hpp): each section's keys in table order, the lists element by element.

#include "cohort/io/scenario_loader.hpp"
#include "io/scenario_fields.hpp"
#include "io/yaml_writer.hpp"

namespace cohort {
namespace {

using io::quote;
using io::write_fields;
using io::Writer;

// `key: []` for an empty list, else `key:` and one element per item.
template <class Item, class WriteItem>
void write_list(Writer& w, std::string_view key, const std::vector<Item>& items,
                WriteItem&& write_item) {
  if (items.empty()) return w.line(key, "[]");
  w.open(key);
  for (const Item& item : items) {
    w.item();
    write_item(item);
    w.end_item();
  }
  w.close();
}

void write_agent(Writer& w, const AgentSpec& a) {
  write_fields(w, io::kAgentHeadFields, a);
  write_fields(w, io::kBodyFields<AgentSpec>, a);
  write_fields(w, io::kAgentTailFields, a);
}

void write_expect(Writer& w, const std::vector<ExpectCheck>& expect) {
  if (expect.empty()) return w.line("expect", "{}");
  w.open("expect");
  for (const ExpectCheck& check : expect) {
    w.open(quote(check.path));
    if (check.min) w.line("min", io::format_number(*check.min));
    if (check.max) w.line("max", io::format_number(*check.max));
    if (check.equals) w.line("equals", quote(*check.equals));
    w.close();
  }
  w.close();
}

}  // namespace

std::string to_resolved_yaml(const ScenarioSpec& spec) {
  Writer w;
  w.raw("# Resolved scenario: every value written out, defaults included.\n");
  // The top-level rows the table cannot write alone: the lists, the kinds, the optional mission.
  const auto by_hand = [&](std::string_view key) {
    if (key == "kinds") {
      if (spec.kinds.empty()) {
        w.line("kinds", "{}");
        return true;
      }
      w.open("kinds");
      for (const KindSpec& kind : spec.kinds) {
        w.open(quote(kind.name));
        write_fields(w, io::kBodyFields<KindSpec>, kind);
        write_fields(w, io::kKindFields, kind);
        w.close();
      }
      w.close();
    } else if (key == "agents") {
      write_list(w, key, spec.agents, [&](const AgentSpec& a) { write_agent(w, a); });
    } else if (key == "obstacles") {
      write_list(w, key, spec.obstacles, [&](const ObstacleSpec& o) {
        write_fields(w, io::kObstacleFields, o, io::variant_bit(o.shape));
      });
    } else if (key == "faults") {
      write_list(w, key, spec.faults, [&](const FaultSpec& f) {
        write_fields(w, io::kFaultFields, f, io::variant_bit(f.mode));
      });
    } else if (key == "mission") {
      if (spec.mission) {
        w.open("mission");
        write_fields(w, io::kMissionFields, *spec.mission);
        w.close();
      }
    } else if (key == "expect") {
      write_expect(w, spec.expect);
    } else {
      return false;
    }
    return true;
  };
  write_fields(w, io::kTopFields, spec, io::kAnyVariant, by_hand);
  return w.str();
}

}  // namespace cohort
