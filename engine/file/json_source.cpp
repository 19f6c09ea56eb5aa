#include "engine/file/json_source.h"

#include <charconv>
#include <cmath>

namespace skygraph {

SourcePos JsonSource::at(const std::string& pointer) const {
  auto it = positions.find(pointer);
  return it == positions.end() ? SourcePos{} : it->second;
}

SourcePos JsonSource::keyAt(const std::string& pointer) const {
  auto it = key_positions.find(pointer);
  return it == key_positions.end() ? at(pointer) : it->second;
}

std::string pointerToken(std::string_view key) {
  std::string s;
  for (char c : key) {
    if (c == '~')
      s += "~0";
    else if (c == '/')
      s += "~1";
    else
      s += c;
  }
  return s;
}

size_t utf8Length(std::string_view text, size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  if (lead < 0x80) return 1;
  size_t more = 0;
  unsigned cp = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    more = 1;
    cp = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    more = 2;
    cp = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    more = 3;
    cp = lead & 0x07u;
  } else {
    return 0;
  }
  if (i + more >= text.size()) return 0;
  for (size_t k = 1; k <= more; ++k) {
    const auto b = static_cast<unsigned char>(text[i + k]);
    if ((b & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b & 0x3Fu);
  }
  const unsigned min = more == 1 ? 0x80 : more == 2 ? 0x800 : 0x10000;
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return more + 1;
}

bool isValidUtf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8Length(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

namespace {

struct Failure {
  SourcePos pos;
  std::string message;
};

class Reader {
 public:
  Reader(std::string_view text, const JsonLimits& limits, JsonSource& out)
      : text_(text), limits_(limits), out_(out) {}

  void parseDocument() {
    // Editors on some systems start UTF-8 files with a byte order mark; it carries no meaning.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") {
      i_ = 3;
      line_start_ = 3;
    }
    skipSpace();
    out_.value = parseValue("", 0);
    skipSpace();
    if (i_ < text_.size()) fail("unexpected text after the end of the JSON document");
  }

 private:
  [[noreturn]] void fail(const std::string& message) { throw Failure{pos(), message}; }

  SourcePos pos() const { return {line_, static_cast<int>(i_ - line_start_) + 1}; }

  bool atEnd() const { return i_ >= text_.size(); }
  char peek() const { return text_[i_]; }

  void advance() {
    if (text_[i_] == '\n') {
      ++line_;
      line_start_ = i_ + 1;
    }
    ++i_;
  }

  void skipSpace() {
    while (!atEnd()) {
      const char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
        advance();
      else
        break;
    }
  }

  void expect(char c, const char* what) {
    if (atEnd()) fail(std::string("unexpected end of file, expected ") + what);
    if (peek() != c) fail(std::string("expected ") + what + ", found '" + peek() + "'");
    advance();
  }

  Json parseValue(const std::string& pointer, int depth) {
    if (depth >= limits_.max_depth)
      fail("nested too deep (more than " + std::to_string(limits_.max_depth) + " levels)");
    if (atEnd()) fail("unexpected end of file, expected a value");
    out_.positions[pointer] = pos();
    const char c = peek();
    if (c == '{') return parseObject(pointer, depth);
    if (c == '[') return parseArray(pointer, depth);
    if (c == '"') return Json(parseString());
    if (c == '-' || (c >= '0' && c <= '9')) return parseNumber();
    if (matchWord("true")) return Json(true);
    if (matchWord("false")) return Json(false);
    if (matchWord("null")) return Json(nullptr);
    fail(std::string("unexpected character '") + c + "'");
  }

  bool matchWord(std::string_view w) {
    if (text_.substr(i_, w.size()) != w) return false;
    for (size_t k = 0; k < w.size(); ++k) advance();
    return true;
  }

  Json parseObject(const std::string& pointer, int depth) {
    advance();  // '{'
    Json obj = Json::object();
    skipSpace();
    if (!atEnd() && peek() == '}') {
      advance();
      return obj;
    }
    for (;;) {
      skipSpace();
      if (atEnd()) fail("unexpected end of file inside an object");
      if (peek() != '"') fail(std::string("expected a key in quotes, found '") + peek() + "'");
      const SourcePos key_pos = pos();
      std::string key = parseString();
      if (obj.contains(key)) {
        throw Failure{key_pos, "duplicate key \"" + key + "\""};
      }
      const std::string child = pointer + "/" + pointerToken(key);
      out_.key_positions[child] = key_pos;
      skipSpace();
      expect(':', "':' after the key");
      skipSpace();
      obj[key] = parseValue(child, depth + 1);
      skipSpace();
      if (atEnd()) fail("unexpected end of file inside an object, expected ',' or '}'");
      if (peek() == ',') {
        advance();
        continue;
      }
      if (peek() == '}') {
        advance();
        return obj;
      }
      fail(std::string("expected ',' or '}' in an object, found '") + peek() + "'");
    }
  }

  Json parseArray(const std::string& pointer, int depth) {
    advance();  // '['
    Json arr = Json::array();
    skipSpace();
    if (!atEnd() && peek() == ']') {
      advance();
      return arr;
    }
    for (;;) {
      skipSpace();
      arr.push_back(parseValue(pointer + "/" + std::to_string(arr.size()), depth + 1));
      skipSpace();
      if (atEnd()) fail("unexpected end of file inside a list, expected ',' or ']'");
      if (peek() == ',') {
        advance();
        continue;
      }
      if (peek() == ']') {
        advance();
        return arr;
      }
      fail(std::string("expected ',' or ']' in a list, found '") + peek() + "'");
    }
  }

  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      if (atEnd()) fail("unexpected end of file in a \\u escape");
      const char c = peek();
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        v |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        v |= static_cast<unsigned>(c - 'A' + 10);
      else
        fail("bad hex digit in a \\u escape");
      advance();
    }
    return v;
  }

  static void appendUtf8(std::string& s, unsigned cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  void appendUtf8Sequence(std::string& s) {
    const size_t n = utf8Length(text_, i_);
    if (n == 0)
      fail("invalid UTF-8 in a string (byte " + hexByte(static_cast<unsigned char>(peek())) +
           "; a file must be UTF-8)");
    s.append(text_.substr(i_, n));
    for (size_t k = 0; k < n; ++k) advance();
  }

  static std::string hexByte(unsigned b) {
    static const char* kHex = "0123456789ABCDEF";
    return std::string("0x") + kHex[(b >> 4) & 15] + kHex[b & 15];
  }

  std::string parseString() {
    const SourcePos start = pos();
    advance();  // opening quote
    std::string s;
    for (;;) {
      const bool line_end = !atEnd() && (peek() == '\n' || peek() == '\r');
      if (atEnd() || line_end)
        throw Failure{start, "unterminated string (a string must end with '\"' on its own line)"};
      const char c = peek();
      if (c == '"') {
        advance();
        return s;
      }
      if (static_cast<unsigned char>(c) < 0x20) fail("control character inside a string");
      if (static_cast<unsigned char>(c) >= 0x80) {
        appendUtf8Sequence(s);
        continue;
      }
      if (c != '\\') {
        s += c;
        advance();
        continue;
      }
      const SourcePos escape = pos();
      advance();
      if (atEnd()) throw Failure{start, "unterminated string"};
      const char e = peek();
      advance();
      switch (e) {
        case '"': s += '"'; break;
        case '\\': s += '\\'; break;
        case '/': s += '/'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (!matchWord("\\u")) fail("unpaired surrogate in a \\u escape");
            const unsigned lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("unpaired surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("unpaired surrogate in a \\u escape");
          }
          appendUtf8(s, cp);
          break;
        }
        default: throw Failure{escape, std::string("unknown escape '\\") + e + "'"};
      }
    }
  }

  Json parseNumber() {
    const size_t start = i_;
    bool is_float = false;
    if (peek() == '-') advance();
    if (atEnd() || !(peek() >= '0' && peek() <= '9')) fail("expected a digit");
    if (peek() == '0') {
      advance();
    } else {
      while (!atEnd() && peek() >= '0' && peek() <= '9') advance();
    }
    if (!atEnd() && peek() == '.') {
      is_float = true;
      advance();
      if (atEnd() || !(peek() >= '0' && peek() <= '9')) fail("expected a digit after '.'");
      while (!atEnd() && peek() >= '0' && peek() <= '9') advance();
    }
    if (!atEnd() && (peek() == 'e' || peek() == 'E')) {
      is_float = true;
      advance();
      if (!atEnd() && (peek() == '+' || peek() == '-')) advance();
      if (atEnd() || !(peek() >= '0' && peek() <= '9')) fail("expected a digit in the exponent");
      while (!atEnd() && peek() >= '0' && peek() <= '9') advance();
    }
    const char* b = text_.data() + start;
    const char* e = text_.data() + i_;
    if (!is_float) {
      std::int64_t v = 0;
      auto r = std::from_chars(b, e, v);
      if (r.ec == std::errc() && r.ptr == e) return Json(v);
      // Too large for an integer: keep it as a real.
    }
    double d = 0;
    auto r = std::from_chars(b, e, d);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(d)) fail("number out of range");
    return Json(d);
  }

  std::string_view text_;
  const JsonLimits& limits_;
  JsonSource& out_;
  size_t i_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
};

}  // namespace

bool parseJsonSource(std::string_view text, const JsonLimits& limits, JsonSource& out,
                     JsonError& error) {
  out = JsonSource{};
  if (text.size() > limits.max_bytes) {
    error = {{1, 1},
             "file too large (" + std::to_string(text.size()) + " bytes; the limit is " +
                 std::to_string(limits.max_bytes) + ")"};
    return false;
  }
  try {
    Reader(text, limits, out).parseDocument();
    return true;
  } catch (const Failure& f) {
    error = {f.pos, f.message};
    out = JsonSource{};
    return false;
  }
}

}  // namespace skygraph
