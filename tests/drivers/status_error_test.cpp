// Every error bit of a status packet, decoded into a message that names the servo.
#include "drivers/dynamixel/status_error.h"

#include <gtest/gtest.h>

#include "drivers/dynamixel/packet.h"

namespace skygraph::dynamixel {
namespace {

TEST(StatusError, EachBitHasItsMessage) {
  const std::pair<std::uint8_t, const char*> bits[] = {
      {kInputVoltageError, "input voltage"}, {kAngleLimitError, "angle limit"},
      {kOverheatingError, "overheating"},    {kRangeError, "range"},
      {kChecksumError, "checksum"},          {kOverloadError, "overload"},
      {kInstructionError, "instruction"},    {0x80, "reserved error bit 7"},
  };
  for (const auto& [bit, word] : bits) {
    const std::string m = describeStatusError(12, bit);
    EXPECT_EQ(m.rfind("servo 12 reports " + std::string(word), 0), 0u) << m;
    EXPECT_EQ(statusErrorPhrases(bit).size(), 1u);
  }
}

TEST(StatusError, SeveralBitsAreListedLowestFirst) {
  const std::string m = describeStatusError(4, kOverloadError | kOverheatingError);
  EXPECT_EQ(m,
            "servo 4 reports overheating: the internal temperature is above the highest limit "
            "temperature; overload: the load exceeds the maximum torque");
  EXPECT_EQ(statusErrorPhrases(0x7F).size(), 7u);
}

TEST(StatusError, NoBitNoMessage) {
  EXPECT_EQ(describeStatusError(1, 0), "");
}

TEST(StatusError, ParsedFromARecordedStatusPacket) {
  // Servo 3 answers a ping with overload and overheating set: error byte 0x24.
  const Bytes status{0xFF, 0xFF, 0x03, 0x02, 0x24, 0xD6};
  PacketParser parser;
  parser.feed(status);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->code, kOverloadError | kOverheatingError);
  EXPECT_NE(describeStatusError(p->id, p->code).find("servo 3 reports overheating"),
            std::string::npos);
}

}  // namespace
}  // namespace skygraph::dynamixel
