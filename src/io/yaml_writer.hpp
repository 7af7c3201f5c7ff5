#pragma once
// The block-style YAML of scenario.resolved.yaml. Hand-written rather than YAML::Emitter so the
// layout is stable and numbers use the shortest text that reads back as the same double.

#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace cohort::io {

// Double-quoted YAML string: safe for any text, including ones that look like numbers or bools.
inline std::string quote(std::string_view text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\x%02x", c);
          out += escape;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

// ["a", "b"]: a flow list of quoted ids.
inline std::string id_list(const std::vector<std::string>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + quote(ids[i]);
  return out + "]";
}

class Writer {
 public:
  // `key: value` at the current indent (right after the "- " of a list element just opened).
  void line(std::string_view key, const std::string& value) {
    if (pending_item_) {
      pending_item_ = false;
    } else {
      out_ << std::string(static_cast<std::size_t>(indent_), ' ');
    }
    out_ << key << ": " << value << '\n';
  }
  // `key:` opening a nested block.
  void open(std::string_view key) {
    out_ << std::string(static_cast<std::size_t>(indent_), ' ') << key << ":\n";
    indent_ += 2;
  }
  void close() { indent_ -= 2; }
  // `- ` starting a list element whose first key follows on the same line; its keys are indented
  // by two more until end_item().
  void item() {
    out_ << std::string(static_cast<std::size_t>(indent_), ' ') << "- ";
    pending_item_ = true;
    indent_ += 2;
  }
  void end_item() { indent_ -= 2; }
  // `- value`: a list element that is a single value.
  void entry(const std::string& value) {
    out_ << std::string(static_cast<std::size_t>(indent_), ' ') << "- " << value << '\n';
  }
  void raw(const std::string& text) { out_ << text; }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
  int indent_ = 0;
  bool pending_item_ = false;
};

}  // namespace cohort::io
