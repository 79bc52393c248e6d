// The one exact text form of a double: shortest digits that read back to
// the same bits.
#include "common/core/exact_number.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace strider {
namespace {

TEST(ExactNumber, RoundTripsBitForBit) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 123456.789, -0.0, 5.005302380664545e-05, 6000.0,
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max()}) {
    const double back = std::strtod(exact_number(v).c_str(), nullptr);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << exact_number(v);
  }
}

TEST(ExactNumber, IsTheShortestOfFixedAndScientific) {
  EXPECT_EQ(exact_number(0.1), "0.1");
  EXPECT_EQ(exact_number(20), "20");
  EXPECT_EQ(exact_number(2.5e-05), "2.5e-05");
  EXPECT_EQ(exact_number(0.4), "0.4");
  EXPECT_EQ(exact_number(std::nan("")), "nan");
  EXPECT_EQ(exact_number(-std::nan("")), "nan");
  EXPECT_EQ(exact_number(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace strider
