#include "cohort/io/output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

namespace cohort {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "cohort-output-1";  // the manifest's "format"

std::string in_quotes(const fs::path& p) {
  std::string out(1, '\'');  // built by appending: GCC 12 warns (-Wrestrict) on "'" + string
  out += p.string();
  out += '\'';
  return out;
}

std::string errno_text(int e) { return std::strerror(e); }

// The target as an absolute, lexically normal path without a trailing separator.
fs::path absolute_target(const fs::path& target) {
  fs::path abs = fs::absolute(target).lexically_normal();
  if (abs.has_relative_path() && abs.filename().empty()) abs = abs.parent_path();
  return abs;
}

// What follows the rules of the header: the one sentence every refusal ends with.
constexpr const char* kWhatWorks =
    "cohort writes only into a new folder, an empty folder, or a folder it wrote before (one with "
    "a "
    ".cohort-run.json manifest); choose another output folder";

[[noreturn]] void refuse(const fs::path& target, const std::string& what) {
  throw OutputError(target.string() + ": " + what + "; " + kWhatWorks);
}

bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name != kManifestName;
}

std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The umask, read without changing it for long (the process is single-threaded here).
mode_t current_umask() {
  const mode_t mask = umask(0);
  umask(mask);
  return mask;
}

// rename(2) with flags (RENAME_NOREPLACE, RENAME_EXCHANGE); -1 with errno set on failure.
int rename_with(const fs::path& from, const fs::path& to, unsigned flags) {
  return renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags);
}

// Holds flock(LOCK_EX) on a folder: cohort processes publishing beside each other take turns.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) : fd_(open(dir.c_str(), O_RDONLY | O_DIRECTORY)) {
    if (fd_ < 0) throw std::runtime_error("cannot open " + dir.string() + ": " + errno_text(errno));
    while (flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) {
        const int e = errno;
        close(fd_);
        throw std::runtime_error("cannot lock " + dir.string() + ": " + errno_text(e));
      }
    }
  }
  ~FolderLock() { close(fd_); }  // closing releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &tm);
  return buffer;
}

void write_manifest(const fs::path& dir, const OutputManifest& m) {
  Json j = {{"format", kFormat},      {"run_id", m.run_id}, {"command", m.command},
            {"scenario", m.scenario}, {"seed", m.seed},     {"status", m.status},
            {"files", m.files}};
  std::ofstream f(dir / kManifestName, std::ios::binary);
  f << j.dump(2) << '\n';
  f.close();
  if (!f) throw std::runtime_error("cannot write " + (dir / kManifestName).string());
}

}  // namespace

std::optional<OutputManifest> read_manifest(const fs::path& dir) {
  const fs::path path = dir / kManifestName;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || st.type() == fs::file_type::not_found) return std::nullopt;
  const auto invalid = [&](const std::string& why) -> OutputError {
    return OutputError(path.string() + ": not a cohort manifest (" + why +
                       "); cohort will not replace this folder: move it away or choose another "
                       "output folder");
  };
  if (st.type() != fs::file_type::regular) throw invalid("not a regular file");
  std::ifstream in(path, std::ios::binary);
  Json j;
  try {
    j = Json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw invalid("not JSON");
  }
  if (!j.is_object() || j.value("format", "") != kFormat) {
    throw invalid(std::string("no \"format\": \"") + kFormat + "\"");
  }
  OutputManifest m;
  try {
    m.run_id = j.value("run_id", "");
    m.command = j.value("command", "");
    m.scenario = j.value("scenario", "");
    m.seed = j.value("seed", std::uint64_t{0});
    m.status = j.value("status", "");
    if (!j.contains("files") || !j["files"].is_array()) throw invalid("no \"files\" list");
    for (const Json& f : j["files"]) {
      if (!f.is_string() || !plain_name(f.get<std::string>())) {
        throw invalid("\"files\" holds " + f.dump() + ", not a plain file name");
      }
      m.files.push_back(f.get<std::string>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw invalid(e.what());
  }
  return m;
}

OutputState check_output_dir(const fs::path& target) {
  if (target.empty()) throw OutputError("the output folder is empty text; name a folder");
  const fs::path abs = absolute_target(target);
  if (abs == abs.root_path()) refuse(target, "is the root folder");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(abs, ec);
  if (ec && st.type() != fs::file_type::not_found) {
    refuse(target, "cannot be examined (" + ec.message() + ")");
  }
  switch (st.type()) {
    case fs::file_type::not_found: {
      // Its parent is created: the first folder up the path that exists must be a folder.
      for (fs::path up = abs.parent_path(); !up.empty(); up = up.parent_path()) {
        const fs::file_status ps = fs::status(up, ec);
        if (ps.type() == fs::file_type::not_found) {
          if (up == up.root_path()) break;
          continue;
        }
        if (ps.type() != fs::file_type::directory) {
          refuse(target, "cannot be created: " + in_quotes(up) + " is not a folder");
        }
        break;
      }
      return OutputState::kAbsent;
    }
    case fs::file_type::symlink: {
      const fs::path to = fs::read_symlink(abs, ec);
      refuse(target, "is a symbolic link (to " + in_quotes(to) +
                         "), and cohort does not write through links: name the folder itself");
    }
    case fs::file_type::regular:
      refuse(target, "is a file, not a folder (cohort never replaces a file)");
    case fs::file_type::block:
    case fs::file_type::character:
      refuse(target, "is a device, not a folder");
    case fs::file_type::fifo:
      refuse(target, "is a pipe, not a folder");
    case fs::file_type::socket:
      refuse(target, "is a socket, not a folder");
    case fs::file_type::directory:
      break;
    default:
      refuse(target, "is not a folder");
  }
  // A folder: never the one we stand in, nor one that holds it (the swap would pull the current
  // folder out from under the shell).
  const fs::path here = fs::current_path(ec);
  const fs::path real = fs::canonical(abs, ec);
  if (!here.empty() && !real.empty()) {
    const auto [end, _] = std::mismatch(real.begin(), real.end(), here.begin(), here.end());
    if (end == real.end()) {
      refuse(target, real == here ? "is the current folder" : "holds the current folder");
    }
  }
  std::vector<std::string> names;
  try {
    names = entries_of(abs);
  } catch (const fs::filesystem_error& e) {
    refuse(target, std::string("cannot be listed (") + e.code().message() + ")");
  }
  if (names.empty()) return OutputState::kEmptyFolder;
  if (read_manifest(abs)) return OutputState::kEarlierRun;
  const auto has = [&](const char* n) { return std::binary_search(names.begin(), names.end(), n); };
  if (has("summary.json") && has("trajectory.csv")) {
    refuse(target, "looks like a run folder of an older cohort, which wrote no " +
                       std::string(kManifestName) +
                       ", so cohort cannot tell its files from others (remove it yourself if it "
                       "holds nothing else)");
  }
  std::string example = in_quotes(names.front());
  refuse(target, "is a folder with " + std::to_string(names.size()) + " entr" +
                     (names.size() == 1 ? "y" : "ies") + " (" + example +
                     (names.size() > 1 ? ", ..." : "") + ") that no cohort run wrote");
}

OutputStaging::OutputStaging(fs::path target) : target_(std::move(target)) {
  check_output_dir(target_);
  const fs::path abs = absolute_target(target_);
  name_ = abs.filename().string();
  std::error_code ec;
  fs::create_directories(abs.parent_path(), ec);
  if (ec) {
    throw OutputError(target_.string() + ": cannot create its folder " +
                      in_quotes(abs.parent_path()) + ": " + ec.message());
  }
  parent_ = fs::canonical(abs.parent_path());

  // Staging folders of cohort processes that are gone (killed): theirs to remove, and only theirs.
  const std::string prefix = "." + name_ + ".cohort-";
  for (const fs::directory_entry& e : fs::directory_iterator(parent_, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0 || !e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string rest = n.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || rest.size() - dash != 7) continue;
    const std::string pid_text = rest.substr(0, dash);
    if (!std::all_of(pid_text.begin(), pid_text.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    const long pid = std::stol(pid_text);
    if (pid <= 0 || pid == static_cast<long>(getpid())) continue;
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove_all(e.path(), rm);
  }

  // Ours: .NAME.cohort-PID-XXXXXX beside the target, so the final rename stays on one filesystem.
  std::string pattern = (parent_ / (prefix + std::to_string(getpid()) + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) {
    throw OutputError(target_.string() + ": cannot create a staging folder in " +
                      in_quotes(parent_) + ": " + errno_text(errno));
  }
  staging_ = pattern;
  run_id_ = utc_stamp() + "-" + std::to_string(getpid()) + "-" + pattern.substr(pattern.size() - 6);
}

OutputStaging::~OutputStaging() {
  if (published_ || keep_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // our own mkdtemp folder
}

void OutputStaging::publish(OutputManifest manifest, bool carry_listed) {
  if (published_) throw std::logic_error("OutputStaging::publish called twice");
  manifest.run_id = run_id_;
  manifest.files.clear();
  for (const std::string& n : entries_of(staging_)) {
    if (plain_name(n)) manifest.files.push_back(n);
  }
  const fs::path target = parent_ / name_;

  // Keeps what was made under a visible name of its own when the target may not take it.
  const auto keep_aside = [&](const std::string& why) {
    const fs::path kept = parent_ / (name_ + "-" + run_id_);
    keep_ = true;
    if (rename_with(staging_, kept, RENAME_NOREPLACE) == 0) {
      staging_ = kept;
      throw OutputError(why + "; this output is in " + in_quotes(kept) + " instead");
    }
    throw OutputError(why + "; this output is in " + in_quotes(staging_) + " instead");
  };

  const FolderLock lock(parent_);
  for (int attempt = 0; attempt < 8; ++attempt) {
    OutputState state;
    try {
      state = check_output_dir(target);
    } catch (const OutputError& e) {
      keep_aside(std::string(e.what()) + " (it changed while this ran)");
    }

    // Nothing there: one rename, which fails if someone else got there first.
    if (state == OutputState::kAbsent) {
      write_manifest(staging_, manifest);
      fs::permissions(staging_, static_cast<fs::perms>(0777 & ~current_umask()));
      if (rename_with(staging_, target, RENAME_NOREPLACE) == 0) {
        published_ = true;
        return;
      }
      if (errno == EEXIST || errno == ENOTEMPTY) continue;  // look again
      throw std::runtime_error("cannot move " + staging_.string() + " to " + target.string() +
                               ": " + errno_text(errno));
    }

    // An empty folder or an earlier output: build the complete new folder, then swap.
    const OutputManifest old = read_manifest(target).value_or(OutputManifest{});
    const std::set<std::string> old_files(old.files.begin(), old.files.end());
    std::set<std::string> files(manifest.files.begin(), manifest.files.end());
    if (carry_listed && !old.run_id.empty()) {
      // The same output with more files: it keeps saying what it is.
      manifest.run_id = old.run_id;
      manifest.command = old.command;
      manifest.scenario = old.scenario;
      manifest.seed = old.seed;
      manifest.status = old.status;
    }
    std::vector<std::string> linked, moved;  // carried over as hard links / moved just before
    if (carry_listed) {
      for (const std::string& f : old.files) {
        if (files.count(f) != 0) continue;
        struct stat st {};
        if (lstat((target / f).c_str(), &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
          moved.push_back(f);
          files.insert(f);
        } else if (link((target / f).c_str(), (staging_ / f).c_str()) == 0) {
          files.insert(f);
        }
      }
    }
    std::vector<std::string> others;  // what cohort did not write: carried over untouched
    for (const std::string& n : entries_of(target)) {
      if (n == kManifestName || old_files.count(n) != 0) continue;
      if (files.count(n) != 0) {
        keep_aside(target.string() + ": " + in_quotes(n) +
                   " is not a file of the earlier run, and this output has a file of that name");
      }
      others.push_back(n);
    }
    manifest.files.assign(files.begin(), files.end());
    write_manifest(staging_, manifest);
    // Other files as hard links, so they are in the target at every moment; folders (and what
    // cannot be linked) are moved in just before the swap.
    for (const std::string& n : others) {
      struct stat st {};
      const bool is_dir = lstat((target / n).c_str(), &st) == 0 && S_ISDIR(st.st_mode);
      if (!is_dir && link((target / n).c_str(), (staging_ / n).c_str()) == 0) {
        linked.push_back(n);
      } else {
        moved.push_back(n);
      }
    }
    struct stat target_stat {};
    if (stat(target.c_str(), &target_stat) == 0)
      chmod(staging_.c_str(), target_stat.st_mode & 07777);
    for (const std::string& n : moved) rename_with(target / n, staging_ / n, RENAME_NOREPLACE);
    if (rename_with(staging_, target, RENAME_EXCHANGE) != 0) {
      const int e = errno;
      for (const std::string& n : moved) rename_with(staging_ / n, target / n, RENAME_NOREPLACE);
      throw std::runtime_error("cannot swap " + staging_.string() + " with " + target.string() +
                               ": " + errno_text(e));
    }
    published_ = true;

    // staging_ now names the earlier folder: remove its listed files and the links, give back
    // anything that appeared meanwhile, and remove the folder.
    std::error_code ec;
    for (const std::string& f : old.files) {
      struct stat st {};
      if (lstat((staging_ / f).c_str(), &st) != 0) continue;
      if (S_ISDIR(st.st_mode)) {
        fs::remove_all(staging_ / f, ec);  // a folder the earlier output listed as its own
      } else {
        unlink((staging_ / f).c_str());
      }
    }
    unlink((staging_ / kManifestName).c_str());
    for (const std::string& n : linked) unlink((staging_ / n).c_str());
    for (const std::string& n : entries_of(staging_)) {
      rename_with(staging_ / n, target / n, RENAME_NOREPLACE);
    }
    if (rmdir(staging_.c_str()) != 0) {
      // Something could not be given back (a name taken meanwhile): keep it in sight.
      fs::rename(staging_, parent_ / (name_ + "-leftover-" + run_id_), ec);
    }
    return;
  }
  keep_aside(target.string() + ": other processes keep writing here");
}

}  // namespace cohort
