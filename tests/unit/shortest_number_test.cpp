// The CSV writers' numbers (append_number, through shortest_number.cpp's Dragonbox digits) are
// the bytes std::to_chars writes, over every kind of double: random bit patterns (every
// exponent, subnormals), the ranges a run writes, short decimals, whole numbers, and the edges
// where the fixed and scientific texts are equally long.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "cohort/io/run_writer.hpp"

namespace cohort {
namespace {

std::string reference(double v) {
  if (v == 0.0) return "0";  // append_number writes -0 as "0"
  char buffer[64];
  return {buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr};
}

std::string ours(double v) {
  std::string out;
  append_number(out, v);
  return out;
}

int mismatches(const std::vector<double>& values) {
  int bad = 0;
  for (double v : values) {
    if (ours(v) != reference(v)) {
      if (++bad <= 5)
        ADD_FAILURE() << std::hexfloat << v << ": " << ours(v) << " vs " << reference(v);
    }
  }
  return bad;
}

TEST(ShortestNumber, HandPickedTexts) {
  EXPECT_EQ(ours(0.1), "0.1");
  EXPECT_EQ(ours(-0.0), "0");
  EXPECT_EQ(ours(1e-4), "1e-04");      // shorter than 0.0001
  EXPECT_EQ(ours(1.5e-4), "0.00015");  // as long as 1.5e-04: fixed on a tie
  EXPECT_EQ(ours(1e5), "1e+05");       // shorter than 100000
  EXPECT_EQ(ours(123456.0), "123456");
  EXPECT_EQ(ours(1.2e6), "1200000");  // as long as 1.2e+06
  EXPECT_EQ(ours(-2.5), "-2.5");
  EXPECT_EQ(ours(1e-100), "1e-100");
  EXPECT_EQ(ours(0.30000000000000004), "0.30000000000000004");
  EXPECT_EQ(ours(5e-324), "5e-324");
}

TEST(ShortestNumber, RandomBitPatternsMatchToChars) {
  std::mt19937_64 rng(7);
  std::vector<double> values;
  while (values.size() < 400000) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) values.push_back(v);
  }
  EXPECT_EQ(mismatches(values), 0);
}

TEST(ShortestNumber, RunRangesAndShortDecimalsMatchToChars) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> values;
  for (int k = 0; k < 200000; ++k) {
    const double scale = std::pow(10.0, static_cast<int>(unit(rng) * 40.0) - 20);
    values.push_back((unit(rng) - 0.5) * scale);                               // any digits
    values.push_back(std::round(unit(rng) * 1e6) / std::pow(10.0, k % 12));    // short decimals
    values.push_back(std::round((unit(rng) - 0.5) * std::pow(10.0, k % 19)));  // whole numbers
  }
  // Powers of ten and their neighbours, where the lengths of the two texts cross.
  for (int e = -320; e <= 308; ++e) {
    for (double m : {1.0, 1.5, 2.0, 9.5, 1.25, 3.0}) {
      const double v = m * std::pow(10.0, e);
      values.push_back(v);
      values.push_back(std::nextafter(v, 0.0));
      values.push_back(std::nextafter(v, std::numeric_limits<double>::infinity()));
    }
  }
  EXPECT_EQ(mismatches(values), 0);
}

}  // namespace
}  // namespace cohort
