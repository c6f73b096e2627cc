#include "util/text.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace fwuav {
namespace {

TEST(Text, TrimRemovesSpacesTabsAndLineEnds) {
  EXPECT_EQ(Trim(" \t a b \r\n"), "a b");
  EXPECT_EQ(Trim("   "), "");
}

TEST(Text, SplitKeepsEmptyParts) {
  EXPECT_EQ(Split("a,,b", ','), (std::vector<std::string_view>{"a", "", "b"}));
  EXPECT_EQ(Split("", ','), (std::vector<std::string_view>{""}));
}

TEST(Text, ParseIntegerIsStrictAndRangeChecked) {
  EXPECT_EQ(ParseInteger<int>("42"), 42);
  EXPECT_EQ(ParseInteger<int>("-7"), -7);
  EXPECT_FALSE(ParseInteger<int>(""));
  EXPECT_FALSE(ParseInteger<int>("4 2"));
  EXPECT_FALSE(ParseInteger<int>("2.5"));
  EXPECT_FALSE(ParseInteger<int>("2147483648"));  // INT_MAX + 1
  EXPECT_EQ(ParseInteger<std::uint64_t>("18446744073709551615"), UINT64_MAX);
  EXPECT_FALSE(ParseInteger<std::uint64_t>("18446744073709551616"));  // 2^64
  EXPECT_FALSE(ParseInteger<std::uint64_t>("-1"));
  EXPECT_FALSE(ParseInteger<std::uint64_t>("99999999999999999999999"));
}

TEST(Text, NumberFormats) {
  EXPECT_EQ(CsvDouble(0.1), "0.10000000000000001");  // 17 significant digits
  EXPECT_EQ(CsvDouble(2e7), "20000000");
  EXPECT_EQ(ShortestDouble(0.1), "0.1");
  EXPECT_EQ(ShortestDouble(2e7), "2e7");
  EXPECT_EQ(ShortestDouble(5e-5), "5e-5");
  EXPECT_EQ(ShortestDouble(1.0), "1.0");
  EXPECT_EQ(ParseDouble("1e-3"), 1e-3);
  EXPECT_FALSE(ParseDouble("1e-3x"));
}

}  // namespace
}  // namespace fwuav
