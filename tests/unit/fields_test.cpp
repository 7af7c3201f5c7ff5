// The field-table machinery (src/io/fields.hpp) with a table built at run time, as a component
// that owns a free `params:` map would supply it: reading, range checks, unknown keys and writing
// work as for the constexpr tables of the scenario sections. Private headers: static builds only
// (a shared libcohort does not export them).

#include <gtest/gtest.h>

#ifdef COHORT_STATIC_DEFINE

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "io/fields.hpp"

namespace cohort::io {
namespace {

std::vector<Field<ParamBlock>> law_params() {
  return {slot_number("k", 0, Range{0.0, true, 10.0, false}, "1/s", "gain"),
          slot_number("eps", 1, Range{0.0, false, 1.0, false}, "m", "boundary layer")};
}

// Reads `text` as the map `params` with the run-time table; the block starts at `defaults`.
ParamBlock read_params(const std::string& text, ParamBlock block = {{1.0, 0.05}}) {
  const Document doc("law.yaml", OverrideRecord{});
  const YAML::Node node = YAML::Load(text);
  const MapReader map(Value{&doc, node, node.Mark(), "control.params"}, "a params map");
  const std::vector<Field<ParamBlock>> table = law_params();
  check_fields(map, table);
  read_fields(map, table, block);
  return block;
}

std::string error_of(const std::string& text) {
  try {
    read_params(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(FieldTable, RunTimeTableReadsChecksAndWrites) {
  const ParamBlock block = read_params("{k: 2.5}");
  EXPECT_EQ(block.values, (std::vector<double>{2.5, 0.05}));  // eps keeps its default

  EXPECT_NE(error_of("{k: 11}").find("control.params.k: expected a number in (0, 10], got 11"),
            std::string::npos)
      << error_of("{k: 11}");
  EXPECT_NE(error_of("{kk: 1}").find("unknown key 'kk'; did you mean 'k'? valid keys: k, eps"),
            std::string::npos)
      << error_of("{kk: 1}");
  EXPECT_NE(error_of("{eps: .nan}").find("expected a finite number in [0, 1], got .nan"),
            std::string::npos);

  Writer w;
  write_fields(w, law_params(), ParamBlock{{3.0, 0.25}});
  EXPECT_EQ(w.str(), "k: 3\neps: 0.25\n");
}

}  // namespace
}  // namespace cohort::io

#endif  // COHORT_STATIC_DEFINE
