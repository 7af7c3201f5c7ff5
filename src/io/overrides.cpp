#include "io/overrides.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "io/scenario_fields.hpp"

namespace cohort::io {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> segments;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = path.find('.', begin);
    segments.push_back(path.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return segments;
}

// Joins message parts without the temporaries of a chain of `+`.
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out += ... += parts);
  return out;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

class Applier {
 public:
  explicit Applier(const Override& o) : text_(o.path + "=" + o.value) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw ScenarioError({"--set " + text_, 0, 0, key}, message);
  }

  // Returns the canonical key path ("agents[0].start") of the node it replaced or created.
  std::string apply(YAML::Node& root, const Override& o) const {
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      fail(o.path, "the value is not valid YAML (" + e.msg + "); write it as in a scenario file");
    }
    const std::vector<std::string> segments = split_path(o.path);
    YAML::Node current;
    current.reset(root);  // reset, not assignment: assigning a yaml-cpp handle edits the tree
    std::string canonical;
    std::string created;  // the topmost node this override had to create: it owns all below
    std::size_t i = 0;
    while (i < segments.size()) {
      if (segments[i].empty()) fail(o.path, "empty segment in key path '" + o.path + "'");
      // A key just created, or `key:` with no value: it becomes a map (assignment edits the tree).
      if (!current.IsDefined() || current.IsNull()) {
        current = YAML::Node(YAML::NodeType::Map);
        if (created.empty()) created = canonical;
      }
      if (current.IsMap()) {
        // Keys may contain dots (expect paths): take the longest run of segments naming a key.
        std::size_t used = 1;
        std::string key = segments[i];
        for (std::size_t n = segments.size() - i; n > 1; --n) {
          std::string joined = segments[i];
          for (std::size_t k = 1; k < n; ++k) joined += "." + segments[i + k];
          const YAML::Node& lookup = current;  // const: a lookup must not add the key
          if (lookup[joined]) {
            used = n;
            key = joined;
            break;
          }
        }
        canonical = child_path(canonical, key);
        i += used;
        if (i == segments.size()) {
          current[key] = value;
        } else {
          YAML::Node next = current[key];
          current.reset(next);
        }
      } else if (current.IsSequence()) {
        const std::string& segment = segments[i];
        std::size_t index = current.size();
        if (is_index(segment)) {
          index = std::stoul(segment);
          if (index >= current.size()) {
            fail(canonical, cat("no element ", segment, " in '", canonical, "', which has ",
                                std::to_string(current.size()), " (0-based index)"));
          }
        } else {
          // Elements are named by the key kListIds gives: `id`, or for a fault the `agent` it
          // stops.
          const std::string id_key(list_id_key(canonical));
          std::string ids;
          for (std::size_t k = 0; k < current.size(); ++k) {
            const YAML::Node element = current[k];
            const YAML::Node& lookup = element;  // const: a lookup must not add the key
            const YAML::Node id = element.IsMap() ? lookup[id_key] : YAML::Node();
            if (id && id.IsScalar()) {
              if (id.Scalar() == segment) {
                index = k;
                break;
              }
              ids += ids.empty() ? "" : ", ";
              ids += id.Scalar();
            }
          }
          if (index == current.size()) {
            fail(canonical, cat("no element with ", id_key, " '", segment, "' in '", canonical,
                                "'; use an index or one of the ", id_key, "s: ", ids));
          }
        }
        canonical = index_path(canonical, index);
        ++i;
        if (i == segments.size()) {
          current[index] = value;
        } else {
          YAML::Node next = current[index];
          current.reset(next);
        }
      } else {
        fail(canonical, "'" + canonical + "' is a single value (" + describe(current) +
                            "), so it has no '" + segments[i] + "' inside it");
      }
    }
    return created.empty() ? canonical : created;
  }

  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace

OverrideRecord apply_overrides(YAML::Node& root, std::span<const Override> overrides) {
  OverrideRecord record;
  for (const Override& o : overrides) {
    const Applier applier(o);
    if (o.path.empty()) applier.fail("", "expected KEY=VALUE with a non-empty KEY");
    record.add(applier.apply(root, o), applier.text());
  }
  return record;
}

}  // namespace cohort::io
