#include "drivers/dynamixel/status_error.h"

namespace skygraph::dynamixel {

std::vector<std::string> statusErrorPhrases(std::uint8_t error) {
  // The wording follows what the AX-12 manual says sets each bit.
  static const char* const kPhrases[8] = {
      "input voltage error: the supply voltage is outside the limits in the control table",
      "angle limit error: the goal position is outside the CW/CCW angle limits",
      "overheating: the internal temperature is above the highest limit temperature",
      "range error: an instruction parameter is out of range",
      "checksum error: the servo received a packet with a bad checksum",
      "overload: the load exceeds the maximum torque",
      "instruction error: an undefined instruction, or ACTION without REG_WRITE",
      "reserved error bit 7 is set",
  };
  std::vector<std::string> out;
  for (int bit = 0; bit < 8; ++bit)
    if (error & (1u << bit)) out.emplace_back(kPhrases[bit]);
  return out;
}

std::string describeStatusError(int id, std::uint8_t error) {
  const auto phrases = statusErrorPhrases(error);
  if (phrases.empty()) return {};
  std::string s = "servo " + std::to_string(id) + " reports ";
  for (std::size_t i = 0; i < phrases.size(); ++i) s += (i ? "; " : "") + phrases[i];
  return s;
}

}  // namespace skygraph::dynamixel
