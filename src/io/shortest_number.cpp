// The shortest text that reads back as a double, byte for byte what std::to_chars(out, end,
// value) writes, from fmt's Dragonbox digits: libstdc++'s to_chars spends ~400 instructions on a
// 17-digit number, Dragonbox ~150 (docs/performance.md "Writing results"). Only the digits come
// from fmt; the choice between fixed and scientific text is std::to_chars's own rule, restated
// below, and tests/unit/io/shortest_number_test.cpp holds the two to the same bytes.

#ifndef FMT_HEADER_ONLY
#define FMT_HEADER_ONLY  // the fmt::fmt-header-only target defines it too
#endif
#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "io/text_file.hpp"

namespace cohort {
namespace {

// "00".."99", so the digits go two at a time.
constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The number of decimal digits of v > 0: from its bit length (log10(2) ~ 1233 / 4096), then one
// comparison.
int digit_count(std::uint64_t v) {
  static constexpr std::uint64_t kPowers[] = {1ULL,
                                              10ULL,
                                              100ULL,
                                              1000ULL,
                                              10000ULL,
                                              100000ULL,
                                              1000000ULL,
                                              10000000ULL,
                                              100000000ULL,
                                              1000000000ULL,
                                              10000000000ULL,
                                              100000000000ULL,
                                              1000000000000ULL,
                                              10000000000000ULL,
                                              100000000000000ULL,
                                              1000000000000000ULL,
                                              10000000000000000ULL,
                                              100000000000000000ULL,
                                              1000000000000000000ULL};
  const int guess = ((64 - std::countl_zero(v)) * 1233) >> 12;
  return guess + (v >= kPowers[guess] ? 1 : 0);
}

// Eight digits of v < 10^8, zero-padded, at out: 32-bit arithmetic, two digits at a time.
void put_eight(char* out, std::uint32_t v) {
  const std::size_t high = v / 10000;
  const std::size_t low = v % 10000;
  std::memcpy(out, kPairs + (high / 100) * 2, 2);
  std::memcpy(out + 2, kPairs + (high % 100) * 2, 2);
  std::memcpy(out + 4, kPairs + (low / 100) * 2, 2);
  std::memcpy(out + 6, kPairs + (low % 100) * 2, 2);
}

// The 17 digits of v < 10^17, zero-padded, at out[0..17): a Dragonbox significand of a double
// has at most 17.
void put_seventeen(char* out, std::uint64_t v) {
  const std::uint64_t top = v / 100000000;
  out[0] = static_cast<char>('0' + top / 100000000);
  put_eight(out + 1, static_cast<std::uint32_t>(top % 100000000));
  put_eight(out + 9, static_cast<std::uint32_t>(v % 100000000));
}

}  // namespace

char* shortest_number(char* out, double value) {
  // Zero, non-finite values and whole numbers from 1e15 up (where fixed text would need the
  // double's exact integer, not the shortest digits padded with zeros) go to std::to_chars.
  const double magnitude = std::fabs(value);
  if (!(magnitude < 1e15) || magnitude == 0.0) {
    return std::to_chars(out, out + kMaxNumberText, value).ptr;
  }
  // value = significand * 10^exponent, the shortest significand that reads back as value
  // (the nearest of those when several have as few digits; no trailing zeros).
  const auto decimal = fmt::detail::dragonbox::to_decimal(magnitude);
  const std::uint64_t significand = decimal.significand;
  const int exponent = decimal.exponent;
  const int n = digit_count(significand);
  const int first = n - 1 + exponent;  // the power of ten of the first digit

  // The text is assembled in `text` with copies of fixed length (which compile to a few moves;
  // the bytes past the text are scratch), then moved to `out` in one copy of kMaxNumberText.
  char padded[40] = {};
  put_seventeen(padded, significand);
  const char* digits = padded + (17 - n);  // n digits, then scratch
  char text[56] = {};
  char* at = text;
  if (std::signbit(value)) *at++ = '-';

  // std::to_chars's plain format: the shorter of fixed and scientific, fixed on a tie.
  const int abs_first = first < 0 ? -first : first;
  const int scientific = n + (n > 1 ? 1 : 0) + 2 + (abs_first >= 100 ? 3 : 2);
  int fixed = 0;
  if (exponent >= 0) {
    fixed = n + exponent;
  } else if (first >= 0) {
    fixed = n + 1;
  } else {
    fixed = n + 1 - first;
  }

  if (fixed <= scientific && exponent >= 0) {
    // A whole number below 1e15: its digits, then (at most 5) zeros.
    std::memcpy(at, digits, 17);
    std::memset(at + n, '0', 8);
    at += n + exponent;
  } else if (fixed <= scientific && first >= 0) {
    // The point after the first + 1 (at most 15) digits.
    const int whole = first + 1;
    std::memcpy(at, digits, 16);
    at[whole] = '.';
    std::memcpy(at + whole + 1, digits + whole, 17);
    at += n + 1;
  } else if (fixed <= scientific) {
    // "0.", the (at most 4) zeros after the point, the digits.
    const auto zeros = static_cast<std::size_t>(-first - 1);
    std::memcpy(at, "0.000000", 8);
    std::memcpy(at + 2 + zeros, digits, 17);
    at += 2 + zeros + static_cast<std::size_t>(n);
  } else {
    // d.ddde+XX: the first digit, the point when more follow, an exponent of two or three digits.
    at[0] = digits[0];
    at[1] = '.';
    std::memcpy(at + 2, digits + 1, 16);
    at += n > 1 ? n + 1 : 1;
    *at++ = 'e';
    *at++ = first < 0 ? '-' : '+';
    if (abs_first >= 100) *at++ = static_cast<char>('0' + abs_first / 100);
    std::memcpy(at, kPairs + static_cast<std::size_t>(abs_first % 100) * 2, 2);
    at += 2;
  }
  std::memcpy(out, text, kMaxNumberText);
  return out + (at - text);
}

}  // namespace cohort
