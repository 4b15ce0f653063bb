// rockcut: the TOML guard in front of toml++ (io/config.hpp, guard_toml): a tokenizer of
// TOML 1.0's strings and comments, so that brackets, quotes and non-ASCII text are judged
// where they stand.
#include <cstring>
#include <sstream>

#include "io/config.hpp"

namespace rockcut {

namespace {

// Length of the well-formed UTF-8 sequence starting at text[k] (a byte >= 0x80), or 0 if
// it is not one (a stray continuation byte, an overlong form, a surrogate, > U+10FFFF).
size_t utf8_length(const std::string& text, size_t k) {
  const auto b = [&](size_t i) {
    return i < text.size() ? static_cast<unsigned char>(text[i]) : 0;
  };
  const unsigned char c = b(k);
  const auto cont = [&](size_t i) { return (b(i) & 0xC0) == 0x80; };
  if (c >= 0xC2 && c <= 0xDF) return cont(k + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned char d = b(k + 1);
    if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d > 0x9F)) return 0;  // overlong, surrogate
    return cont(k + 1) && cont(k + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned char d = b(k + 1);
    if ((c == 0xF0 && d < 0x90) || (c == 0xF4 && d > 0x8F)) return 0;  // overlong, > U+10FFFF
    return cont(k + 1) && cont(k + 2) && cont(k + 3) ? 4 : 0;
  }
  return 0;
}

// Where a byte is, for messages: "line 3, column 7" (columns count bytes).
std::string position(const std::string& text, size_t at) {
  size_t line = 1, col = 1;
  for (size_t k = 0; k < at && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// A TOML 1.0 tokenizer just deep enough to know, for every byte, whether it is inside a
// string (basic, literal, multi-line of either) or a comment: brackets count toward the
// nesting only outside them, and non-ASCII text is allowed only inside them (TOML's bare
// keys and values are ASCII). It also refuses control characters anywhere (TOML allows
// none but tab and line ends) and malformed UTF-8. What it lets through, toml++ parses.
//
// Why non-ASCII text needs this care: toml++ 3.3.0 (Debian 12) asks whether a character
// is whitespace wherever it expects whitespace or a value's end, and for most non-ASCII
// characters (U+00A1-U+0499, U+2C5E-U+3057, U+FB26-U+FEFE) that question reaches
// __builtin_unreachable: undefined behaviour (UBSan in the fuzz test). So the guard reads
// the text as toml++ does: a bare value (a number, date, boolean) runs to a value
// terminator (blank, line end, ']', '}', ',', '#'), quotes and brackets in it included,
// and a quote opens a string only where TOML puts one: where a value starts (after '=',
// or in an array after '[', ',' or a line end) or a key part does (at a line's start,
// after '[' of a header, '{', ',' in an inline table or '.').
class TomlGuard {
 public:
  TomlGuard(const std::string& text, const std::string& name) : t_(text), name_(name) {}

  void run() {
    if (t_.size() > kMaxSceneBytes)
      throw ConfigError(name_ + ": file larger than 1 MiB; not a scene file");
    while (k_ < t_.size()) {
      const char c = t_[k_];
      if (bare_ && !std::strchr(" \t\r\n]},#", c)) {
        outside_byte();
        continue;
      }
      bare_ = false;
      if (c == '#') {
        comment();  // its line end, outside the comment, sets last_
      } else if ((c == '"' || c == '\'') && opens_string()) {
        string(c);
        last_ = c;
      } else if (c == '[' || c == '{') {
        if (++depth_ > kMaxDepth)
          fail("brackets nested deeper than " + std::to_string(kMaxDepth) + "; not a scene file");
        // An inline table holds keys; a '[' in a key's place opens a header, else an array.
        open_[depth_ - 1] = c == '{' ? 'T' : key_ ? 'H' : 'A';
        key_ = c == '{' || key_;
        last_ = c;
        ++k_;
      } else if (c == ']' || c == '}') {
        if (depth_ > 0) --depth_;
        key_ = false;  // after a value or a header's name
        last_ = c;
        ++k_;
      } else {
        if (c == '=') key_ = false;
        if (c == ',') key_ = depth_ > 0 && open_[depth_ - 1] == 'T';
        if (c == '\n' && depth_ == 0) key_ = true;
        const bool blank = c == ' ' || c == '\t' || c == '\r' || c == '\n';
        bare_ = !blank && c != '=' && c != ',' && !key_ && value_starts();
        outside_byte();
      }
    }
  }

 private:
  static constexpr int kMaxDepth = 8;

  // Where a value starts: after '=', or in an array after '[', ',' or a line end.
  bool value_starts() const {
    if (last_ == '=') return true;
    return depth_ > 0 && open_[depth_ - 1] == 'A' && std::strchr("[,\n", last_) != nullptr;
  }
  bool opens_string() const {
    return key_ ? std::strchr("[{,.\n", last_) != nullptr : value_starts();
  }
  // One byte outside strings and comments: ASCII, not a control character.
  void outside_byte() {
    const char c = t_[k_];
    if (static_cast<unsigned char>(c) >= 0x80)
      fail(
          "non-ASCII text outside a string or comment (TOML keys and values are ASCII; put "
          "such text in quotes)");
    plain_byte();
    if (c != ' ' && c != '\t' && c != '\r') last_ = c;
    ++k_;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw ConfigError(name_ + ": " + position(t_, k_) + ": " + why);
  }
  bool at(const char* s) const { return t_.compare(k_, std::strlen(s), s) == 0; }

  // One byte that TOML allows nowhere or only as a line end.
  void plain_byte() const {
    const unsigned char c = static_cast<unsigned char>(t_[k_]);
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      std::ostringstream o;
      o << "byte " << k_ << " is a control character (0x" << std::hex << int(c)
        << "); not a scene file";
      fail(o.str());
    }
  }
  // One character of a string or comment: ASCII or a whole UTF-8 sequence.
  void text_char(bool newline_ok) {
    const unsigned char c = static_cast<unsigned char>(t_[k_]);
    if (c < 0x80) {
      if (c == '\n' && !newline_ok) return;  // the caller ends the token here
      plain_byte();
      ++k_;
      return;
    }
    const size_t n = utf8_length(t_, k_);
    if (n == 0) fail("byte " + std::to_string(k_) + " is not valid UTF-8");
    k_ += n;
  }
  void comment() {
    while (k_ < t_.size() && t_[k_] != '\n') text_char(false);
  }
  // A string opened by quote q at k_; escapes only in basic ("...") strings.
  void string(char q) {
    const std::string three(3, q);
    const bool multi = at(three.c_str());
    k_ += multi ? 3 : 1;
    while (k_ < t_.size()) {
      const char c = t_[k_];
      if (!multi && c == '\n') return;  // unterminated: toml++ reports it
      if (c == q && (!multi || at(three.c_str()))) {
        k_ += multi ? 3 : 1;
        // A multi-line string may end in one or two quotes before its closing three.
        for (int extra = 0; multi && extra < 2 && k_ < t_.size() && t_[k_] == q; ++extra) ++k_;
        return;
      }
      if (c == '\\' && q == '"') {
        ++k_;
        const auto blank = [this] {
          return k_ < t_.size() &&
                 (t_[k_] == ' ' || t_[k_] == '\t' || t_[k_] == '\r' || t_[k_] == '\n');
        };
        if (multi && blank()) {
          // A line-ending backslash: toml++ asks whether the first character after its
          // whitespace is whitespace too (see the class comment).
          while (blank()) ++k_;
          if (k_ < t_.size() && static_cast<unsigned char>(t_[k_]) >= 0x80)
            fail(
                "non-ASCII text right after a line-ending backslash (toml++ 3.3 cannot read "
                "it); begin that line with an ASCII character");
          continue;
        }
        // toml++ asks whether an escaped character is whitespace (a line-ending backslash)
        // in a multi-line string; no escape is a non-ASCII character anyway.
        if (multi && k_ < t_.size() && static_cast<unsigned char>(t_[k_]) >= 0x80)
          fail("a backslash before non-ASCII text (not a TOML escape)");
        if (k_ < t_.size()) text_char(multi);
        continue;
      }
      text_char(multi);
    }
  }

  const std::string& t_;
  const std::string& name_;
  size_t k_ = 0;
  int depth_ = 0;
  char last_ = '\n';           // the last byte outside strings and comments that is not a blank
  bool key_ = true;            // a key's place (a line's start, an inline table), not a value's
  bool bare_ = false;          // inside a bare value: no string or bracket opens before its end
  char open_[kMaxDepth] = {};  // each open bracket: 'H' header, 'A' array, 'T' inline table
};

}  // namespace

bool valid_utf8(const std::string& s) {
  for (size_t k = 0; k < s.size();) {
    if (static_cast<unsigned char>(s[k]) < 0x80) {
      ++k;
      continue;
    }
    const size_t n = utf8_length(s, k);
    if (n == 0) return false;
    k += n;
  }
  return true;
}

void guard_toml(const std::string& text, const std::string& name) { TomlGuard(text, name).run(); }

}  // namespace rockcut
