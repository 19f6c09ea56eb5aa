// Packets against byte sequences written by hand from the Protocol 1.0 definition and the
// AX-12 manual's examples; the parser on garbage, broken and swallowed packets.
#include "drivers/dynamixel/packet.h"

#include <gtest/gtest.h>

namespace skygraph::dynamixel {
namespace {

TEST(Packet, InstructionsMatchTheRecordedBytes) {
  EXPECT_EQ(ping(1), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
  // Read the internal temperature (address 0x2B, one byte) of servo 1.
  EXPECT_EQ(readData(1, 0x2B, 1), (Bytes{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));
  // Set every servo's id to 1, by broadcast.
  EXPECT_EQ(writeData(kBroadcastId, 3, {1}),
            (Bytes{0xFF, 0xFF, 0xFE, 0x04, 0x03, 0x03, 0x01, 0xF6}));
  // Register goal position 500 (0x01F4) for servo 1, then the broadcast ACTION.
  EXPECT_EQ(regWrite(1, 0x1E, {0xF4, 0x01}),
            (Bytes{0xFF, 0xFF, 0x01, 0x05, 0x04, 0x1E, 0xF4, 0x01, 0xE2}));
  EXPECT_EQ(action(), (Bytes{0xFF, 0xFF, 0xFE, 0x02, 0x05, 0xFA}));
  EXPECT_EQ(reset(0), (Bytes{0xFF, 0xFF, 0x00, 0x02, 0x06, 0xF7}));
}

TEST(Packet, SyncWriteOfTwoGoals) {
  // Goal position 0x0200 for servo 1 and 0x0150 for servo 2: address 30, 2 bytes each.
  EXPECT_EQ(
      syncWrite(30, 2, {{1, {0x00, 0x02}}, {2, {0x50, 0x01}}}),
      (Bytes{0xFF, 0xFF, 0xFE, 0x0A, 0x83, 0x1E, 0x02, 0x01, 0x00, 0x02, 0x02, 0x50, 0x01, 0xFE}));
}

TEST(Packet, SyncWriteOfFourServosAsInTheManual) {
  // Position and speed of servos 0..3 (the AX-12 manual's SYNC_WRITE example).
  const Bytes expected{0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00,
                       0x50, 0x01, 0x01, 0x20, 0x02, 0x60, 0x03, 0x02, 0x30, 0x00,
                       0x70, 0x01, 0x03, 0x20, 0x02, 0x80, 0x03, 0x12};
  EXPECT_EQ(syncWrite(0x1E, 4,
                      {{0, {0x10, 0x00, 0x50, 0x01}},
                       {1, {0x20, 0x02, 0x60, 0x03}},
                       {2, {0x30, 0x00, 0x70, 0x01}},
                       {3, {0x20, 0x02, 0x80, 0x03}}}),
            expected);
}

TEST(Packet, SyncWriteRefusesAnEntryOfTheWrongSize) {
  try {
    syncWrite(30, 2, {{1, {0x00, 0x02}}, {7, {0x50}}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("servo 7"), std::string::npos) << e.what();
  }
}

TEST(Packet, StatusPacketOfATemperatureRead) {
  const Bytes status{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB};  // 32 degrees C, no error
  EXPECT_EQ(statusPacket(1, 0, {0x20}), status);
  PacketParser parser;
  parser.feed(status);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 1);
  EXPECT_EQ(p->code, 0);
  EXPECT_EQ(p->params, Bytes{0x20});
  EXPECT_FALSE(parser.next());
  EXPECT_TRUE(parser.takeDropped().empty());
}

TEST(PacketParser, FindsPacketsFedOneByteAtATime) {
  const Bytes a = statusPacket(3, 0, {0x00, 0x02});
  const Bytes b = statusPacket(4, 0x20, {});
  PacketParser parser;
  std::vector<Packet> got;
  for (std::uint8_t byte : a) {
    parser.feed(&byte, 1);
    while (auto p = parser.next()) got.push_back(*p);
  }
  for (std::uint8_t byte : b) {
    parser.feed(&byte, 1);
    while (auto p = parser.next()) got.push_back(*p);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].id, 3);
  EXPECT_EQ(got[0].params, (Bytes{0x00, 0x02}));
  EXPECT_EQ(got[1].id, 4);
  EXPECT_EQ(got[1].code, 0x20);
}

TEST(PacketParser, SkipsGarbageAndSaysHowMuch) {
  Bytes line{0x00, 0x13, 0xFF, 0x42, 0xFE};  // 5 bytes, one 0xFF not followed by another
  const Bytes good = statusPacket(5, 0, {0x10});
  line.insert(line.end(), good.begin(), good.end());
  PacketParser parser;
  parser.feed(line);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 5);
  const auto dropped = parser.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].kind, Dropped::Kind::kGarbage);
  EXPECT_EQ(dropped[0].bytes, 5u);
  EXPECT_EQ(describe(dropped[0]), "5 bytes of garbage before a packet header");
}

TEST(PacketParser, ThreeHeaderBytesStartOneLater) {
  Bytes line{0xFF};
  const Bytes good = ping(9);
  line.insert(line.end(), good.begin(), good.end());
  PacketParser parser;
  parser.feed(line);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 9);
}

TEST(PacketParser, RejectsABadChecksumAndNamesTheId) {
  Bytes bad = statusPacket(6, 0, {0x01, 0x02});
  bad.back() ^= 0x01;
  const Bytes good = statusPacket(7, 0, {});
  PacketParser parser;
  parser.feed(bad);
  parser.feed(good);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 7);
  const auto dropped = parser.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].kind, Dropped::Kind::kBadChecksum);
  EXPECT_EQ(dropped[0].id, 6);
  EXPECT_EQ(dropped[0].bytes, bad.size());
}

TEST(PacketParser, RejectsImpossibleLengths) {
  for (std::uint8_t length : {0x00, 0x01, 0xFB}) {
    Bytes line{0xFF, 0xFF, 0x02, length};
    const Bytes good = statusPacket(2, 0, {0x05});
    line.insert(line.end(), good.begin(), good.end());
    PacketParser parser;
    parser.feed(line);
    const auto p = parser.next();
    ASSERT_TRUE(p) << "length " << int(length);
    EXPECT_EQ(p->params, Bytes{0x05});
    const auto dropped = parser.takeDropped();
    ASSERT_FALSE(dropped.empty());
    EXPECT_EQ(dropped[0].kind, Dropped::Kind::kBadLength);
    EXPECT_EQ(dropped[0].id, 2);
  }
}

TEST(PacketParser, FindsTheGoodPacketThatAShortOneSwallowed) {
  // A reply cut short after 4 bytes, then a whole one: the first one's length takes bytes of
  // the second, its checksum fails, and the parser finds the second inside it.
  const Bytes whole = statusPacket(8, 0, {0x00, 0x02, 0x00, 0x00});
  Bytes line(whole.begin(), whole.begin() + 4);
  line.insert(line.end(), whole.begin(), whole.end());
  PacketParser parser;
  parser.feed(line);
  const auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 8);
  EXPECT_EQ(p->params, (Bytes{0x00, 0x02, 0x00, 0x00}));
  EXPECT_FALSE(parser.next());
  const auto dropped = parser.takeDropped();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].kind, Dropped::Kind::kBadChecksum);
  EXPECT_EQ(dropped[0].bytes, 4u);
}

TEST(PacketParser, AShortPacketWaitsAndSaysHowFarItGot) {
  const Bytes whole = statusPacket(11, 0, {0x01, 0x02});
  PacketParser parser;
  parser.feed(whole.data(), 5);
  EXPECT_FALSE(parser.next());
  const auto part = parser.partial();
  ASSERT_TRUE(part);
  EXPECT_EQ(part->id, 11);
  EXPECT_EQ(part->have, 5u);
  EXPECT_EQ(part->need, whole.size());
  parser.feed(whole.data() + 5, whole.size() - 5);
  EXPECT_TRUE(parser.next());
  EXPECT_FALSE(parser.partial());
}

TEST(PacketParser, RandomGarbageNeverHidesTheGoodPackets) {
  // Noise with many 0xFF bytes around 200 good packets: every one of them is found.
  std::uint32_t state = 12345;
  auto rnd = [&] { return state = state * 1664525u + 1013904223u; };
  Bytes line;
  for (int k = 0; k < 200; ++k) {
    const int noise = rnd() % 7;
    // Noise ends in a non-0xFF byte so it cannot run into the next header.
    for (int i = 0; i < noise; ++i) line.push_back(rnd() % 3 == 0 ? 0xFF : rnd() & 0x7F);
    line.push_back(0x00);
    const Bytes good =
        statusPacket(static_cast<std::uint8_t>(k % 200), 0, {static_cast<std::uint8_t>(k), 0x11});
    line.insert(line.end(), good.begin(), good.end());
  }
  PacketParser parser;
  parser.feed(line);
  int found = 0;
  while (auto p = parser.next())
    if (p->params.size() == 2 && p->params[1] == 0x11 && p->params[0] == found) ++found;
  EXPECT_EQ(found, 200);
}

}  // namespace
}  // namespace skygraph::dynamixel
