// Writing a graph file so that it diffs well under version control: Json is a sorted map and
// its dump() reorders and re-indents everything, so a save after moving one node would rewrite
// the whole file. These keep what the user did not change as it was in the file.
#pragma once

#include <optional>
#include <string>

#include "engine/core/json_value.h"

namespace skygraph::app {

// `original` is the text of the file as it was read (or last written); `value` the document now.
// Returns text that parses to exactly `value`, where every value equal to its original keeps its
// original bytes, objects keep their original key order (new keys after them), and only what
// changed is written anew (2-space indent at its depth, like dump(2); on one line where its
// container was on one line). The text around the top value, such as the final newline, stays.
// Falls back to dumpGraphOrdered(value) + "\n" when `original` does not parse.
// Throws Json::type_error where dump() would (strings that are not UTF-8).
std::string rewritePreserving(const std::string& original, const Json& value);

// A fresh dump(2) of a graph with its keys in the order people read a graph file
// ("skygraph", "name", "description", "params", "run", "composites", "nodes", "links", "ui";
// inside nodes "id", "type", "params"; links "from", "to"; params "value", "help"), other keys
// after, alphabetically. Inline composites are ordered like the graph.
std::string dumpGraphOrdered(const Json& value);

namespace detail {
// rewritePreserving without its final check that the text reads back as `value` (nor the
// fallback when it doesn't), so tests can see the rewrite itself; nothing when `original` does
// not parse.
std::optional<std::string> rewriteSpans(const std::string& original, const Json& value);
}  // namespace detail

}  // namespace skygraph::app
