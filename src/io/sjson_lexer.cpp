#include "io/sjson_lexer.h"

#include <bit>
#include <charconv>
#include <cstdio>
#include <cstring>

#include "vela/error.h"

namespace vela::io {
namespace {

bool is_word_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word_char(char c) { return is_word_start(c) || is_digit(c); }
// Numbers take every character that could belong to one, so that "1.5x" is one
// bad token rather than a number followed by a word.
bool is_number_char(char c) { return is_word_char(c) || c == '.' || c == '+' || c == '-'; }

bool starts_with_hex_prefix(std::string_view s) {
  return s.size() >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
}

}  // namespace

const char* describe(TokenKind kind) {
  switch (kind) {
    case TokenKind::kEnd:
      return "end of file";
    case TokenKind::kLBrace:
      return "'{'";
    case TokenKind::kRBrace:
      return "'}'";
    case TokenKind::kLBracket:
      return "'['";
    case TokenKind::kRBracket:
      return "']'";
    case TokenKind::kAssign:
      return "'='";
    case TokenKind::kString:
      return "a string";
    case TokenKind::kNumber:
      return "a number";
    case TokenKind::kWord:
      return "a word";
  }
  return "a token";
}

void SjsonLexer::fail(uint32_t line, const std::string& what) const {
  throw Error(source_ + ":" + std::to_string(line) + ": " + what);
}

void SjsonLexer::skip_blanks_and_comments() {
  const size_t n = text_.size();
  while (pos_ < n) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == ',' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (c == '/' && pos_ + 1 < n && text_[pos_ + 1] == '/') {
      const void* eol = std::memchr(text_.data() + pos_, '\n', n - pos_);
      pos_ = eol ? size_t(static_cast<const char*>(eol) - text_.data()) : n;
    } else if (c == '/' && pos_ + 1 < n && text_[pos_ + 1] == '*') {
      const uint32_t start_line = line_;
      const size_t close = text_.find("*/", pos_ + 2);
      if (close == std::string_view::npos) fail(start_line, "unterminated /* comment");
      for (size_t i = pos_; i < close; ++i) line_ += text_[i] == '\n';
      pos_ = close + 2;
    } else {
      return;
    }
  }
}

Token SjsonLexer::next() {
  skip_blanks_and_comments();
  Token t;
  t.line = line_;
  if (pos_ >= text_.size()) return t;
  const char c = text_[pos_];
  const size_t start = pos_;
  switch (c) {
    case '{':
      t.kind = TokenKind::kLBrace;
      break;
    case '}':
      t.kind = TokenKind::kRBrace;
      break;
    case '[':
      t.kind = TokenKind::kLBracket;
      break;
    case ']':
      t.kind = TokenKind::kRBracket;
      break;
    case '=':
    case ':':
      t.kind = TokenKind::kAssign;
      break;
    default:
      break;
  }
  if (t.kind != TokenKind::kEnd) {
    t.text = text_.substr(start, 1);
    ++pos_;
    return t;
  }
  if (c == '"') {
    size_t i = pos_ + 1;
    // A backslash escapes the next character, but never a line break.
    while (i < text_.size() && text_[i] != '"' && text_[i] != '\n')
      i += text_[i] == '\\' && i + 1 < text_.size() && text_[i + 1] != '\n' ? 2 : 1;
    if (i >= text_.size() || text_[i] != '"') fail(line_, "unterminated string");
    t.kind = TokenKind::kString;
    t.text = text_.substr(pos_ + 1, i - pos_ - 1);
    pos_ = i + 1;
    return t;
  }
  if (is_digit(c) || c == '-' || c == '+' || c == '.') {
    while (pos_ < text_.size() && is_number_char(text_[pos_])) ++pos_;
    t.kind = TokenKind::kNumber;
  } else if (is_word_start(c)) {
    while (pos_ < text_.size() && is_word_char(text_[pos_])) ++pos_;
    t.kind = TokenKind::kWord;
  } else {
    const unsigned char u = static_cast<unsigned char>(c);
    char buf[48];
    if (u >= 0x20 && u < 0x7f) {
      std::snprintf(buf, sizeof buf, "unexpected character '%c'", c);
    } else {
      std::snprintf(buf, sizeof buf, "unexpected byte 0x%02x", u);
    }
    fail(line_, buf);
  }
  t.text = text_.substr(start, pos_ - start);
  return t;
}

std::string quoted(std::string_view text) {
  constexpr size_t kMaxShown = 40;
  // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "lit" + std::string.
  std::string out(1, '\'');
  out.append(text.substr(0, kMaxShown));
  out.append(text.size() > kMaxShown ? "...'" : "'");
  return out;
}

std::string decode_string(std::string_view raw) {
  std::string out;
  out.reserve(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\' || i + 1 == raw.size()) {
      out += raw[i];
      continue;
    }
    const char e = raw[++i];
    switch (e) {
      case 'n':
        out += '\n';
        break;
      case 't':
        out += '\t';
        break;
      case 'r':
        out += '\r';
        break;
      case '"':
      case '\\':
      case '/':
        out += e;
        break;
      default:
        out += '\\';
        out += e;
    }
  }
  return out;
}

bool parse_double(std::string_view text, double& out) {
  bool negative = false;
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) {
    negative = text[0] == '-';
    text.remove_prefix(1);
  }
  // from_chars takes neither a '+' nor a second sign; both are rejected here.
  if (text.empty() || text[0] == '+' || text[0] == '-') return false;
  std::chars_format format = std::chars_format::general;
  if (starts_with_hex_prefix(text)) {
    text.remove_prefix(2);
    format = std::chars_format::hex;
    if (text.empty() || text[0] == '+' || text[0] == '-') return false;
  }
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out, format);
  // Out-of-range values come back as errc::result_out_of_range: treat as not a number.
  if (ec != std::errc() || ptr != end) return false;
  if (negative) out = -out;
  return true;
}

bool parse_binary_exact(std::string_view text, double& out) {
  const bool c99 = starts_with_hex_prefix(text) ||
                   (text.size() > 2 && text[0] == '-' && starts_with_hex_prefix(text.substr(1)));
  if (c99) return parse_double(text, out);
  if (text.empty() || text.size() > 16) return false;
  uint64_t bits = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, bits, 16);
  if (ec != std::errc() || ptr != end) return false;
  out = std::bit_cast<double>(bits);
  return true;
}

}  // namespace vela::io
