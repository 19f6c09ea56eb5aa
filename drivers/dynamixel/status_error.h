// The error byte of a Protocol 1.0 status packet, bit by bit, as messages naming the servo.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skygraph::dynamixel {

enum StatusErrorBit : std::uint8_t {
  kInputVoltageError = 1 << 0,
  kAngleLimitError = 1 << 1,
  kOverheatingError = 1 << 2,
  kRangeError = 1 << 3,
  kChecksumError = 1 << 4,
  kOverloadError = 1 << 5,
  kInstructionError = 1 << 6,
};

// One phrase per set bit, lowest bit first ("overload: ..."); bit 7 is reserved and named so.
std::vector<std::string> statusErrorPhrases(std::uint8_t error);

// "servo 3 reports overload: ...; overheating: ...", or empty when `error` is 0.
std::string describeStatusError(int id, std::uint8_t error);

}  // namespace skygraph::dynamixel
