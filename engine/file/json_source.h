// A JSON reader that remembers where each value stands in the text, so that every problem in a
// graph file can be reported as file:line:column. Refuses duplicate keys, too-deep nesting and
// too-large input instead of guessing.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>

#include "engine/core/json_value.h"

namespace skygraph {

struct SourcePos {
  int line = 0;    // from 1; 0 when unknown
  int column = 0;  // from 1, in bytes
};

struct JsonLimits {
  size_t max_bytes = 16u << 20;
  int max_depth = 64;
};

struct JsonSource {
  Json value;
  // JSON pointer ("/nodes/2/params/alpha") -> where that value starts.
  std::unordered_map<std::string, SourcePos> positions;
  // Where the key of an object member starts, by the member's pointer.
  std::unordered_map<std::string, SourcePos> key_positions;

  SourcePos at(const std::string& pointer) const;
  SourcePos keyAt(const std::string& pointer) const;
};

struct JsonError {
  SourcePos pos;
  std::string message;
};

// On failure returns false and fills `error`.
bool parseJsonSource(std::string_view text, const JsonLimits& limits, JsonSource& out,
                     JsonError& error);

// The length of the UTF-8 character at text[i] (RFC 3629: no overlong forms, no surrogates,
// nothing past U+10FFFF), or 0 when the bytes there are no valid UTF-8.
size_t utf8Length(std::string_view text, size_t i);
bool isValidUtf8(std::string_view text);

// JSON pointer escaping of one reference token ('~' -> "~0", '/' -> "~1").
std::string pointerToken(std::string_view key);

}  // namespace skygraph
