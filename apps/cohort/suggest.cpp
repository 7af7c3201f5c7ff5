#include "suggest.hpp"

#include <algorithm>
#include <vector>

#include "cohort/io/edit_distance.hpp"

namespace cohort::cli {
namespace {

// The nearest of `names` to `word` when it is close enough to be a typo (at most a third of its
// letters off, and at least one), else "".
std::string nearest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = edit_distance(word, n);
    if (d < best_distance) {
      best_distance = d;
      best = n;
    }
  }
  return best;
}

// Top-level scenario keys a user may write as an option by mistake.
constexpr const char* kScenarioKeys[] = {"seed", "dt", "duration", "name", "description"};

}  // namespace

std::string usage_hint(const CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> commands;
  for (const CLI::App* sub :
       app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
    commands.push_back(sub->get_name());
  }
  // The first word that is not an option names the command.
  int first = 1;
  while (first < argc && argv[first][0] == '-') ++first;
  if (first >= argc) return "";
  const std::string word = argv[first];
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == word) command = sub;
  }
  if (command == nullptr) {
    const std::string near = nearest(word, commands);
    std::string hint = "unknown command '" + word + "'";
    if (!near.empty()) return hint + "; did you mean " + near + "?";
    std::string list;
    for (const std::string& c : commands) list += (list.empty() ? "" : ", ") + c;
    return hint + "; the commands are " + list + " (cohort --help)";
  }
  // An option the command does not have.
  std::vector<std::string> options;
  for (const CLI::Option* o : command->get_options()) {
    for (const std::string& n : o->get_lnames()) options.push_back(n);
  }
  for (int k = first + 1; k < argc; ++k) {
    std::string arg = argv[k];
    if (arg.rfind("--", 0) != 0 || arg.size() < 3) continue;
    std::string value = k + 1 < argc ? argv[k + 1] : "VALUE";
    const auto eq = arg.find('=');
    if (eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const std::string name = arg.substr(2);
    if (std::find(options.begin(), options.end(), name) != options.end()) continue;
    const bool has_set = std::find(options.begin(), options.end(), "set") != options.end();
    std::string hint = arg;
    hint.append(" is not an option of ").append(word);
    if (has_set && std::find(std::begin(kScenarioKeys), std::end(kScenarioKeys), name) !=
                       std::end(kScenarioKeys)) {
      hint.append("; to set the scenario's ").append(name).append(" write --set ");
      hint.append(name).append("=").append(value);
      return hint;
    }
    const std::string near = nearest(name, options);
    if (!near.empty()) return hint.append("; did you mean --").append(near).append("?");
  }
  return "";
}

}  // namespace cohort::cli
