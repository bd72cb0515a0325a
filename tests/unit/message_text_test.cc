#include "common/message_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace gymrpc {
namespace {

TEST(MessageTextTest, ShortStringsAreEchoedWhole) {
  EXPECT_EQ(ShortForMessage(""), "");
  EXPECT_EQ(ShortForMessage("Taxi-v9"), "Taxi-v9");
  const std::string exactly(kMaxEchoedBytes, 'h');
  EXPECT_EQ(ShortForMessage(exactly), exactly);
}

TEST(MessageTextTest, LongStringsKeepTheirStartAndSayHowLongTheyWere) {
  const std::string huge(10000, 'X');
  EXPECT_EQ(ShortForMessage(huge), std::string(kMaxEchoedBytes, 'X') + "... (10000 bytes)");
}

TEST(MessageTextTest, TheCutNeverSplitsAUtf8Character) {
  // 63 ASCII bytes, then two-byte characters: byte 64 is the middle of "é".
  const std::string text = std::string(63, 'a') + "éééé";
  const std::string shortened = ShortForMessage(text);
  EXPECT_EQ(shortened, std::string(63, 'a') + "... (71 bytes)");
  // Three-byte characters all the way.
  std::string euros;
  for (int i = 0; i < 30; ++i) euros += "€";
  EXPECT_EQ(ShortForMessage(euros).substr(0, 63), euros.substr(0, 63));
  EXPECT_EQ(ShortForMessage(euros).substr(63), "... (90 bytes)");
}

TEST(MessageTextTest, NumbersAreExactAndShort) {
  EXPECT_EQ(ExactNumber(1.0 + 1e-9), "1.000000001");
  EXPECT_EQ(ExactNumber(0.1), "0.1");
  EXPECT_EQ(ExactNumber(-2.0), "-2");
  EXPECT_EQ(ExactNumber(1e300), "1e+300");
  EXPECT_EQ(ExactNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(ExactNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(std::stod(ExactNumber(1.0 / 3.0)), 1.0 / 3.0);
}

}  // namespace
}  // namespace gymrpc
