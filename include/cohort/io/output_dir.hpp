#pragma once
// Where a command may write, and how it gets there without destroying anything it did not write.
// One set of rules for every command that writes a folder (run, world/launch, sweep, plot) and for
// the Python module; docs/ARCHITECTURE.md "The run folder".
//
// A target folder is accepted when it
//   - does not exist (its parent is created),
//   - is an empty folder, or
//   - holds an earlier cohort output: a manifest `.cohort-run.json` listing the files it wrote.
// Anything else (a file, a device, a symlink, a folder with other content and no manifest, the
// current folder or one of its parents, `/`) is refused with OutputError before anything runs.
//
// A process writes into a staging folder of its own, created beside the target (mkdtemp), and
// publish() moves it into place in one rename: two processes writing to one target never mix, and
// a process killed at any moment leaves the target as it was or holding a complete output.
// Replacing an earlier output removes exactly the files its manifest lists; every other file in
// the folder is carried over (hard-linked into the new folder before the swap, so it is in the
// target at every moment).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cohort/export.hpp"

namespace cohort {

// A target that cannot take the output. what() names the path, says what is wrong and what would
// do instead; the CLI prints it and exits 2.
class COHORT_API OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The manifest's file name, inside the output folder.
inline constexpr const char* kManifestName = ".cohort-run.json";

// What a cohort output folder says about itself (the manifest).
struct OutputManifest {
  std::string run_id;    // unique per process: UTC time, pid and a random suffix
  std::string command;   // "run", "world", "sweep", "plot"
  std::string scenario;  // the scenario's name ("" when none)
  std::uint64_t seed = 0;
  std::string status;              // "completed", "interrupted", "failed" ("" when none)
  std::vector<std::string> files;  // plain names in the folder, written by cohort
};

enum class OutputState {
  kAbsent,       // nothing there
  kEmptyFolder,  // an empty folder
  kEarlierRun,   // a folder with a valid manifest
};

// Classifies `target` by the rules above; throws OutputError when it is refused. Reads only.
COHORT_API OutputState check_output_dir(const std::filesystem::path& target);

// The manifest of `dir`, or nullopt when it has none; throws OutputError when it has one that is
// not valid (a file list with names that are not plain file names).
COHORT_API std::optional<OutputManifest> read_manifest(const std::filesystem::path& dir);

// One process's output on its way to `target`. The constructor checks the target (OutputError),
// creates its parent folder and a fresh staging folder beside it, and removes staging folders
// left by cohort processes that no longer exist (a run killed with SIGKILL).
class COHORT_API OutputStaging {
 public:
  explicit OutputStaging(std::filesystem::path target);
  ~OutputStaging();  // removes the staging folder unless published() or kept
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  const std::filesystem::path& dir() const { return staging_; }    // write here
  const std::filesystem::path& target() const { return target_; }  // as given
  const std::string& run_id() const { return run_id_; }
  bool published() const { return published_; }

  // Writes the manifest (`files` = every file now in the staging folder; run_id filled in) and
  // moves the staging folder into place. With carry_listed, the files an earlier output's
  // manifest lists and the staging folder does not have are kept and listed too (plot adds its
  // figures to a run this way); without, they are removed. Throws OutputError when the target has
  // meanwhile become something that may not be replaced (the staging folder is then kept and the
  // message says where), std::runtime_error when a file operation fails.
  void publish(OutputManifest manifest, bool carry_listed = false);

 private:
  std::filesystem::path target_;
  std::filesystem::path parent_;  // the target's folder, canonical
  std::string name_;              // the target's last component
  std::filesystem::path staging_;
  std::string run_id_;
  bool published_ = false;
  bool keep_ = false;
};

}  // namespace cohort
