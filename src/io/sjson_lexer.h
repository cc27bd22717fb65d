// Tokenizer for ACL's "simplified JSON" (SJSON): `key = value`, optional commas,
// `//` and `/* */` comments, strings in double quotes, bare words (true, false,
// identifiers) and numbers. Internal to the readers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace vela::io {

enum class TokenKind : uint8_t {
  kEnd,       // end of the text
  kLBrace,    // {
  kRBrace,    // }
  kLBracket,  // [
  kRBracket,  // ]
  kAssign,    // = (or :)
  kString,    // "..." (text holds the characters between the quotes, escapes undecoded)
  kNumber,    // starts with a digit, '.', '+' or '-'
  kWord,      // starts with a letter or '_'
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string_view text;
  uint32_t line = 1;
};

// Where the lexer is, to come back to a section later.
struct LexerState {
  size_t pos = 0;
  uint32_t line = 1;
};

const char* describe(TokenKind kind);

class SjsonLexer {
 public:
  SjsonLexer(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  // The next token; commas are separators and never returned. Throws
  // vela::Error on an unexpected character, unterminated string or comment.
  Token next();
  Token peek() {
    const LexerState saved = state();
    const Token t = next();
    restore(saved);
    return t;
  }

  LexerState state() const { return {pos_, line_}; }
  void restore(LexerState s) {
    pos_ = s.pos;
    line_ = s.line;
  }
  size_t remaining_bytes() const { return text_.size() - pos_; }
  const std::string& source() const { return source_; }

  // Throws vela::Error("SOURCE:LINE: what").
  [[noreturn]] void fail(uint32_t line, const std::string& what) const;

 private:
  void skip_blanks_and_comments();

  std::string_view text_;
  std::string source_;
  size_t pos_ = 0;
  uint32_t line_ = 1;
};

// A token for an error message: in single quotes, shortened past 40 characters.
std::string quoted(std::string_view text);

// Decodes the escapes of a string token (\" \\ \/ \n \t \r); other text is kept.
std::string decode_string(std::string_view raw);

// Parses a whole number token: decimal, or C99 hexadecimal ("0x1.8p+3"), with an
// optional sign. Returns false if the token is not entirely a number.
bool parse_double(std::string_view text, double& out);

// Parses ACL's binary-exact form: the IEEE-754 bit pattern of a double in 1 to 16
// hexadecimal digits ("3FF0000000000000" is 1.0), as ACL's clip writer stores it.
// Also accepts a C99 hexadecimal float ("0x1p+0"). Returns false otherwise.
bool parse_binary_exact(std::string_view text, double& out);

}  // namespace vela::io
