// The output rules (output_dir.hpp): which targets are accepted, what publish() replaces and what
// it keeps, staging folders of killed processes, and a target that changes while a run runs.
#include "cohort/io/output_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace cohort {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("cohort_output_dir_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string read(const fs::path& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

ino_t inode(const fs::path& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? st.st_ino : 0;
}

// Publishes an output of `files` (name = content) into target.
void publish(const fs::path& target, const std::vector<std::pair<std::string, std::string>>& files,
             bool carry = false) {
  OutputStaging out(target);
  for (const auto& [name, text] : files) write(out.dir() / name, text);
  OutputManifest m;
  m.command = "test";
  m.seed = 7;
  out.publish(m, carry);
}

std::string refusal(const fs::path& target) {
  try {
    check_output_dir(target);
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputDir, AcceptsAbsentEmptyAndEarlierOutputs) {
  const fs::path d = scratch("accepts");
  EXPECT_EQ(check_output_dir(d / "new"), OutputState::kAbsent);
  EXPECT_EQ(check_output_dir(d / "new" / "deeper"), OutputState::kAbsent);
  fs::create_directory(d / "empty");
  EXPECT_EQ(check_output_dir(d / "empty"), OutputState::kEmptyFolder);
  EXPECT_EQ(check_output_dir(d / "empty/"), OutputState::kEmptyFolder);
  publish(d / "run", {{"a.csv", "1"}});
  EXPECT_EQ(check_output_dir(d / "run"), OutputState::kEarlierRun);
  const auto m = read_manifest(d / "run");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->files, std::vector<std::string>{"a.csv"});
  EXPECT_EQ(m->seed, 7u);
  EXPECT_EQ(m->command, "test");
  EXPECT_FALSE(m->run_id.empty());
}

TEST(OutputDir, RefusesWhatCohortDidNotWrite) {
  const fs::path d = scratch("refuses");
  write(d / "file", "x");
  EXPECT_NE(refusal(d / "file").find("is a file, not a folder"), std::string::npos);
  EXPECT_NE(refusal(d / "file" / "below").find("is not a folder"), std::string::npos);
  fs::create_directory(d / "theirs");
  write(d / "theirs" / "notes.txt", "x");
  EXPECT_NE(refusal(d / "theirs").find("1 entry ('notes.txt') that no cohort run wrote"),
            std::string::npos)
      << refusal(d / "theirs");
  fs::create_directory_symlink(d / "theirs", d / "link");
  EXPECT_NE(refusal(d / "link").find("symbolic link"), std::string::npos);
  EXPECT_NE(refusal("/").find("root folder"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("is a device"), std::string::npos);
  EXPECT_NE(refusal("").find("empty"), std::string::npos);
  // The current folder and the folders holding it, even when empty.
  fs::create_directories(d / "cwd" / "inner");
  const fs::path before = fs::current_path();
  fs::current_path(d / "cwd" / "inner");
  EXPECT_NE(refusal(".").find("is the current folder"), std::string::npos);
  EXPECT_NE(refusal("..").find("holds the current folder"), std::string::npos);
  fs::current_path(before);
  // A manifest that lists a path outside the folder is not a manifest.
  fs::create_directory(d / "forged");
  write(d / "forged" / kManifestName,
        R"({"format": "cohort-output-1", "files": ["../theirs/notes.txt"]})");
  EXPECT_NE(refusal(d / "forged").find("not a plain file name"), std::string::npos);
  EXPECT_EQ(read(d / "theirs" / "notes.txt"), "x");
}

TEST(OutputDir, ReplacesTheEarlierOutputsFilesAndKeepsTheRest) {
  const fs::path d = scratch("replaces");
  publish(d / "run", {{"a.csv", "old"}, {"b.csv", "old"}});
  write(d / "run" / "notes.txt", "mine");
  fs::create_directory(d / "run" / "sub");
  write(d / "run" / "sub" / "x", "mine too");
  const ino_t notes = inode(d / "run" / "notes.txt");
  publish(d / "run", {{"a.csv", "new"}});
  EXPECT_EQ(read(d / "run" / "a.csv"), "new");
  EXPECT_FALSE(fs::exists(d / "run" / "b.csv"));  // the earlier output's, not the new one's
  EXPECT_EQ(read(d / "run" / "notes.txt"), "mine");
  EXPECT_EQ(inode(d / "run" / "notes.txt"), notes);  // the same file, not a copy
  EXPECT_EQ(read(d / "run" / "sub" / "x"), "mine too");
  EXPECT_EQ(read_manifest(d / "run")->files, std::vector<std::string>{"a.csv"});
  // Nothing left beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(OutputDir, CarryKeepsTheListedFiles) {
  const fs::path d = scratch("carry");
  publish(d / "run", {{"a.csv", "run"}, {"fig.png", "old"}});
  const std::string run_id = read_manifest(d / "run")->run_id;
  publish(d / "run", {{"fig.png", "new"}, {"more.png", "new"}}, true);
  EXPECT_EQ(read(d / "run" / "a.csv"), "run");
  EXPECT_EQ(read(d / "run" / "fig.png"), "new");
  const auto m = read_manifest(d / "run");
  EXPECT_EQ(m->files, (std::vector<std::string>{"a.csv", "fig.png", "more.png"}));
  EXPECT_EQ(m->run_id, run_id);  // still the same run, with figures
}

TEST(OutputDir, AnUnpublishedOutputLeavesNothing) {
  const fs::path d = scratch("unpublished");
  fs::path staging;
  {
    OutputStaging out(d / "run");
    staging = out.dir();
    write(staging / "a.csv", "x");
    EXPECT_TRUE(fs::is_directory(staging));
    EXPECT_EQ(staging.parent_path(), fs::canonical(d));
    EXPECT_EQ(staging.filename().string().rfind(".run.cohort-", 0), 0u) << staging;
  }
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(d / "run"));
}

TEST(OutputDir, RemovesTheStagingOfProcessesThatAreGone) {
  const fs::path d = scratch("stale");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // its pid now names no process
  const fs::path dead = d / (".run.cohort-" + std::to_string(child) + "-abcdef");
  const fs::path alive = d / (".run.cohort-" + std::to_string(getppid()) + "-abcdef");
  const fs::path other = d / ".other.cohort-1-abcdef";  // another target's: not ours to judge
  for (const fs::path& p : {dead, alive, other}) fs::create_directory(p);
  OutputStaging out(d / "run");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(other));
}

TEST(OutputDir, ATargetThatChangedMeanwhileKeepsTheOutputAside) {
  const fs::path d = scratch("changed");
  OutputStaging out(d / "run");
  write(out.dir() / "a.csv", "result");
  fs::create_directory(d / "run");
  write(d / "run" / "theirs.txt", "x");  // someone else's folder appeared while it ran
  try {
    out.publish({});
    FAIL() << "published over a folder cohort did not write";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("instead"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(d / "run" / "theirs.txt"), "x");
  EXPECT_EQ(read(d / ("run-" + out.run_id()) / "a.csv"), "result");
}

TEST(OutputDir, AFileOfTheSameNameThatCohortDidNotWriteIsNotReplaced) {
  const fs::path d = scratch("clash");
  publish(d / "run", {{"a.csv", "run"}});
  write(d / "run" / "b.csv", "theirs");
  EXPECT_THROW(publish(d / "run", {{"b.csv", "new"}}), OutputError);
  EXPECT_EQ(read(d / "run" / "b.csv"), "theirs");
  EXPECT_EQ(read(d / "run" / "a.csv"), "run");
}

}  // namespace
}  // namespace cohort
