// libFuzzer target: any bytes as a checkpoint file must be refused with a reason or accepted
// with every field the runner reads of the right type, never a crash or an exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/run/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  skygraph::Json ck;
  if (!skygraph::openCheckpoint(text, ck).empty()) return 0;
  // What resume reads of an accepted checkpoint, as it reads it.
  (void)ck.at("csv_bytes").get<std::uintmax_t>();
  (void)ck.at("events_bytes").get<std::uintmax_t>();
  (void)ck.at("episodes_done").get<long>();
  (void)ck.at("seed").get<std::uint64_t>();
  (void)ck.at("wall_time").get<double>();
  // Sealing what was read gives a checkpoint that opens again.
  skygraph::Json again;
  if (!skygraph::openCheckpoint(skygraph::sealCheckpoint(ck), again).empty()) __builtin_trap();
  return 0;
}
