// docs/scenarios.md against the loader's field tables (scenario_keys()): every key of every
// section has its row, with the table's unit, range, default and enum words, and the docs list
// no key the loader would reject.

#include "cohort/io/scenario_keys.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace cohort {
namespace {

struct DocRow {
  std::map<std::string, std::string> cells;  // by lower-case column name
  int line = 0;
};

struct DocSection {
  std::map<std::string, DocRow> rows;  // by key, from tables whose first column is "key"
  std::string text;                    // everything under the heading
  int line = 0;
};

std::string trim(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The cells of a table row, split at the pipes that are not escaped (`\|` stays in the cell).
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {  // past the leading '|'
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

// The section a heading opens: "## Top level" the top level, "### `apf`" apf; others none.
std::optional<std::string> section_of(const std::string& heading) {
  if (heading == "## Top level") return "";
  const std::size_t open = heading.find('`');
  const std::size_t close = heading.find('`', open + 1);
  if (open == std::string::npos || close == std::string::npos) return std::nullopt;
  return heading.substr(open + 1, close - open - 1);
}

std::map<std::string, DocSection> read_docs(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::map<std::string, DocSection> sections;
  DocSection* current = nullptr;
  std::vector<std::string> header;
  bool in_code = false;
  int number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++number;
    if (line.starts_with("```")) in_code = !in_code;
    if (in_code) continue;
    if (line.starts_with("#")) {
      const auto name = section_of(line);
      current = name ? &sections[*name] : nullptr;
      if (current) current->line = number;
      header.clear();
      continue;
    }
    if (!current) continue;
    current->text += line + "\n";
    if (!line.starts_with("|")) {
      header.clear();
      continue;
    }
    const std::vector<std::string> cells = cells_of(line);
    if (header.empty()) {
      for (const std::string& c : cells) header.push_back(lower(c));
      continue;
    }
    if (cells.empty() || cells[0].starts_with("---") || header[0] != "key") continue;
    // One key per row: `name` (a row naming several keys refers to another section).
    const std::string& first = cells[0];
    if (first.size() < 3 || first.front() != '`' || first.back() != '`' ||
        first.find('`', 1) != first.size() - 1) {
      continue;
    }
    DocRow row;
    row.line = number;
    EXPECT_EQ(cells.size(), header.size()) << path << ":" << number << ": " << line;
    for (std::size_t i = 0; i < cells.size() && i < header.size(); ++i) {
      row.cells[header[i]] = cells[i];
    }
    current->rows[first.substr(1, first.size() - 2)] = row;
  }
  return sections;
}

TEST(ScenarioKeys, DocsListEveryKeyWithItsUnitRangeAndDefault) {
  const std::string path = std::string(COHORT_SOURCE_DIR) + "/docs/scenarios.md";
  const std::map<std::string, DocSection> docs = read_docs(path);
  const std::vector<ScenarioKey> keys = scenario_keys();
  ASSERT_GT(keys.size(), 100u);
  std::map<std::string, std::set<std::string>> known;
  for (const ScenarioKey& k : keys) {
    known[k.section].insert(k.key);
    const std::string name = (k.section.empty() ? "" : k.section + ".") + k.key;
    SCOPED_TRACE(name);
    const auto section = docs.find(k.section);
    if (section == docs.end()) {
      ADD_FAILURE() << path << ": no heading for section '" << k.section << "'";
      continue;
    }
    const auto row = section->second.rows.find(k.key);
    if (row == section->second.rows.end()) {
      ADD_FAILURE() << path << ":" << section->second.line << ": section '" << k.section
                    << "' has no row for `" << k.key << "`";
      continue;
    }
    const auto& cells = row->second.cells;
    const std::string where = path + ":" + std::to_string(row->second.line) + ": ";
    // Unit: the table's, or no unit column and no unit.
    const auto unit = cells.find("unit");
    EXPECT_EQ(unit == cells.end() ? "" : unit->second, k.unit) << where << "unit";
    // Range: a number's or bool's or enum's "valid" starts with it; a vector's names it.
    if (!k.valid.empty()) {
      const auto valid = cells.find("valid");
      ASSERT_NE(valid, cells.end()) << where << "no 'valid' column";
      const bool vector = k.valid.front() == '[' || k.valid.front() == '(';
      if (vector) {
        EXPECT_NE(valid->second.find(k.valid + " each"), std::string::npos)
            << where << "expected '" << k.valid << " each' in '" << valid->second << "'";
      } else {
        EXPECT_TRUE(valid->second.starts_with(k.valid))
            << where << "expected '" << valid->second << "' to start with '" << k.valid << "'";
      }
    }
    // Default: as scenario.resolved.yaml writes it, or "required".
    const auto fallback = cells.find("default");
    if (k.required) {
      ASSERT_NE(fallback, cells.end()) << where << "no 'default' column";
      EXPECT_TRUE(fallback->second.starts_with("required")) << where << fallback->second;
    } else if (!k.default_value.empty()) {
      ASSERT_NE(fallback, cells.end()) << where << "no 'default' column";
      EXPECT_TRUE(fallback->second.starts_with("`" + k.default_value + "`"))
          << where << "expected the default `" << k.default_value << "`, got " << fallback->second;
    }
    for (const std::string& word : k.choices) {
      EXPECT_NE(section->second.text.find("`" + word + "`"), std::string::npos)
          << where << "the section does not name the choice `" << word << "`";
    }
  }
  // And nothing documented that the loader does not know.
  for (const auto& [section, doc] : docs) {
    if (!known.contains(section)) continue;
    for (const auto& [key, row] : doc.rows) {
      EXPECT_TRUE(known[section].contains(key)) << path << ":" << row.line << ": `" << key
                                                << "` is no key of section '" << section << "'";
    }
  }
}

// The public view agrees with what the loader does: a table's default is what an empty section
// resolves to, and its range is what the loader enforces (one key of each type).
TEST(ScenarioKeys, DescribesWhatTheLoaderDoes) {
  const std::vector<ScenarioKey> keys = scenario_keys();
  const auto find = [&](const std::string& section, const std::string& key) {
    for (const ScenarioKey& k : keys) {
      if (k.section == section && k.key == key) return k;
    }
    ADD_FAILURE() << section << "." << key;
    return ScenarioKey{};
  };
  EXPECT_EQ(find("controller", "k_f").valid, "in (0, 1e4]");
  EXPECT_EQ(find("controller", "k_f").default_value, "1");
  EXPECT_EQ(find("controller", "k_f").unit, "1/s");
  EXPECT_EQ(find("apf", "d_safe").valid, "in [0, 1000]");
  EXPECT_EQ(find("network", "drop").valid, "in [0, 1)");
  EXPECT_EQ(find("output", "replay_samples").valid, "integer in [1, 1e7]");
  EXPECT_EQ(find("agents", "offset").valid, "[-1e6, 1e6]");
  EXPECT_EQ(find("agents", "offset").default_value, "[0, 0, 0]");
  EXPECT_EQ(find("controller", "switching").choices,
            (std::vector<std::string>{"sign", "saturation", "tanh"}));
  EXPECT_EQ(find("mission", "allocation").default_value, "auto");
  EXPECT_TRUE(find("obstacles", "radius").required);
  EXPECT_EQ(find("", "description").default_value, "\"\"");
}

}  // namespace
}  // namespace cohort
