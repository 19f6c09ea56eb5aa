// Checkpoint files: the state of a run at the end of an episode, sealed with a checksum of
// their content so that a flipped bit is found instead of resumed from.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/core/json_value.h"

namespace skygraph {

// 64-bit FNV-1a.
std::uint64_t fnv1a64(std::string_view data);

// The file's text: `checkpoint` with "checksum" (16 hex digits) over its dump without it.
std::string sealCheckpoint(Json checkpoint);

// Parses, verifies the checksum and checks the type and range of every field the runner
// reads. Returns why the text is no usable checkpoint, or empty (with `checkpoint` filled).
std::string openCheckpoint(const std::string& text, Json& checkpoint);

}  // namespace skygraph
