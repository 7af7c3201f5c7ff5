#pragma once
// A text file written through one large buffer of its own: the CSV writers append bytes and
// numbers to it directly, with no stream, no locale and no allocation per row (iostreams cost
// more than the formatting itself here, docs/performance.md "Writing results").

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cohort {

class TextFile {
 public:
  TextFile() = default;
  // Creates (truncates) `path`; throws std::runtime_error when it cannot.
  explicit TextFile(const std::filesystem::path& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) throw std::runtime_error("cannot write " + path.string());
    // Not zero-filled: a small file (obstacles.csv, links.csv) touches only the pages it uses.
    buffer_ = std::make_unique_for_overwrite<char[]>(kCapacity);
  }
  TextFile(TextFile&& o) noexcept { *this = std::move(o); }
  TextFile& operator=(TextFile&& o) noexcept {
    if (this != &o) {
      discard();
      path_ = std::move(o.path_);
      file_ = o.file_;
      buffer_ = std::move(o.buffer_);
      used_ = o.used_;
      failed_ = o.failed_;
      o.file_ = nullptr;
      o.used_ = 0;
    }
    return *this;
  }
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;
  ~TextFile() { discard(); }

  void put(char c) {
    if (used_ == kCapacity) flush();
    buffer_[used_++] = c;
  }
  void put(std::string_view s) {
    if (s.size() > kCapacity - used_) {
      flush();
      if (s.size() > kCapacity) {
        write(s.data(), s.size());
        return;
      }
    }
    std::memcpy(buffer_.get() + used_, s.data(), s.size());
    used_ += s.size();
  }
  // Room for at least `n` bytes at the returned pointer; advance() says how many were used.
  char* room(std::size_t n) {
    if (n > kCapacity - used_) flush();
    return buffer_.get() + used_;
  }
  void advance(const char* end) { used_ = static_cast<std::size_t>(end - buffer_.get()); }

  // Writes what is buffered and closes; throws std::runtime_error when a write failed.
  void close() {
    if (file_ == nullptr) return;
    flush();
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (failed_ || !closed) throw std::runtime_error("writing " + path_.string() + " failed");
  }

 private:
  static constexpr std::size_t kCapacity = std::size_t{1} << 20;

  void flush() {
    write(buffer_.get(), used_);
    used_ = 0;
  }
  void write(const char* data, std::size_t n) {
    if (n > 0 && file_ != nullptr && std::fwrite(data, 1, n, file_) != n) failed_ = true;
  }
  // Closes without writing the rest (a run that is abandoned).
  void discard() {
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;
  bool failed_ = false;
};

// The longest text append_number writes ("-2.2250738585072014e-308").
inline constexpr std::size_t kMaxNumberText = 24;

// The bytes std::to_chars(out, out + kMaxNumberText, value) writes, computed faster
// (shortest_number.cpp).
char* shortest_number(char* out, double value);

// The shortest text that reads back as `value` (std::to_chars), "0" for -0, into `out`, which
// has room for kMaxNumberText bytes; returns the end. Integers below 1e5 in magnitude, whose
// shortest form is their digits, skip the shortest-round-trip search.
inline char* format_number(char* out, double value) {
  if (value == 0.0) {
    *out = '0';
    return out + 1;
  }
  if (value > -1e5 && value < 1e5) {
    const auto i = static_cast<std::int32_t>(value);
    if (static_cast<double>(i) == value) return std::to_chars(out, out + kMaxNumberText, i).ptr;
  }
  return shortest_number(out, value);
}

// A column's last value and its text: a value that did not change since the last row (a
// stationary agent, a planar agent's z) is copied instead of formatted again.
struct NumberCache {
  double value = 0.0;
  std::uint8_t size = 1;
  char text[kMaxNumberText + 8] = {'0'};

  void put(TextFile& f, double v) {
    if (std::memcmp(&v, &value, sizeof v) != 0) {
      value = v;
      size = static_cast<std::uint8_t>(format_number(text, v) - text);
    }
    // The whole of `text` (a copy of fixed length is a few moves); the bytes past `size` are
    // overwritten by what follows.
    char* at = f.room(sizeof text);
    std::memcpy(at, text, sizeof text);
    f.advance(at + size);
  }
};

// The same into a row being assembled at `at` (room for sizeof text bytes); returns the end.
inline char* put_cached(char* at, NumberCache& cell, double v) {
  if (std::memcmp(&v, &cell.value, sizeof v) != 0) {
    cell.value = v;
    cell.size = static_cast<std::uint8_t>(format_number(cell.text, v) - cell.text);
  }
  std::memcpy(at, cell.text, sizeof cell.text);
  return at + cell.size;
}

inline void put_number(TextFile& f, double v) {
  char* at = f.room(kMaxNumberText);
  f.advance(format_number(at, v));
}

}  // namespace cohort
