// A linear pre-parse of TOML that measures nesting without building anything, so a 100000-part
// key is refused in microseconds instead of overflowing toml++'s stack (issue 23, F8).
#include "hjtab/hjb/toml_limits.hpp"

#include "hjtab/error.hpp"

namespace hjtab::hjb {

namespace {

struct Unfollowable {};  // invalid TOML here: toml++ refuses it at or before this point

bool bare_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || static_cast<unsigned char>(c) >= 0x80;  // wider than toml++ is safe
}

class DepthScan {
 public:
  DepthScan(std::string_view text, const std::string& source) : t_(text), source_(source) {}

  void run() {
    try {
      document();
    } catch (const Unfollowable&) {
    }
  }

 private:
  char peek(std::size_t k = 0) const { return p_ + k < t_.size() ? t_[p_ + k] : '\0'; }
  bool at_end() const { return p_ >= t_.size(); }
  void advance() {
    if (t_[p_] == '\n') ++line_;
    ++p_;
  }
  void skip_blank() {
    while (peek() == ' ' || peek() == '\t') ++p_;
  }
  void skip_comment() {
    while (!at_end() && peek() != '\n') ++p_;
  }
  // Blanks, comments and newlines: what may sit between array elements and between lines.
  void skip_space() {
    for (;;) {
      skip_blank();
      if (peek() == '#') {
        skip_comment();
      } else if (peek() == '\n' || peek() == '\r') {
        advance();
      } else {
        return;
      }
    }
  }
  void end_of_line() {
    skip_blank();
    if (peek() == '#') skip_comment();
    if (peek() == '\r') ++p_;
    if (!at_end() && peek() != '\n') throw Unfollowable{};
  }
  void check(long depth) const {
    if (depth > kMaxTomlDepth)
      throw Error(ErrorCode::kInvalidSpec,
                  source_ + ":" + std::to_string(line_) +
                      ": tables, dotted keys, arrays and inline tables nest deeper than " +
                      std::to_string(kMaxTomlDepth) + " levels");
  }

  // At a quote: a basic, literal or multi-line string.
  void skip_string() {
    const char q = peek();
    if (peek(1) == q && peek(2) == q) {
      p_ += 3;
      for (;;) {
        if (at_end()) throw Unfollowable{};
        if (q == '"' && peek() == '\\') {
          advance();
          if (!at_end()) advance();
        } else if (peek() == q && peek(1) == q && peek(2) == q) {
          p_ += 3;
          for (int extra = 0; extra < 2 && peek() == q; ++extra) ++p_;  // """a"""" ends in a quote
          return;
        } else {
          advance();
        }
      }
    }
    ++p_;
    for (;;) {
      if (at_end() || peek() == '\n') throw Unfollowable{};
      if (q == '"' && peek() == '\\' && peek(1) != '\n') {
        p_ += 2;
      } else if (peek() == q) {
        ++p_;
        return;
      } else {
        ++p_;
      }
    }
  }

  // A dotted key a."b".c; returns its number of parts. `depth` is that of the table holding it.
  long key(long depth) {
    long parts = 0;
    for (;;) {
      skip_blank();
      if (peek() == '"' || peek() == '\'') {
        skip_string();
      } else if (bare_key_char(peek())) {
        while (bare_key_char(peek())) ++p_;
      } else {
        throw Unfollowable{};
      }
      check(depth + ++parts - 1);  // all parts but the last are tables; callers check the last
      skip_blank();
      if (peek() != '.') return parts;
      ++p_;
    }
  }

  // A value whose parent container is at `depth`.
  void value(long depth) {
    skip_blank();
    const char c = peek();
    if (c == '"' || c == '\'') {
      skip_string();
    } else if (c == '[') {
      ++p_;
      check(depth + 1);
      for (;;) {
        skip_space();
        if (peek() == ']') break;
        value(depth + 1);
        skip_space();
        if (peek() == ',') {
          ++p_;
        } else if (peek() != ']') {
          throw Unfollowable{};
        }
      }
      ++p_;
    } else if (c == '{') {
      ++p_;
      check(depth + 1);
      skip_space();  // toml++ keeps inline tables on one line; following more text is safe
      if (peek() != '}') {
        for (;;) {
          skip_space();
          key_value(depth + 1);
          skip_space();
          if (peek() == '}') break;
          if (peek() != ',') throw Unfollowable{};
          ++p_;
        }
      }
      ++p_;
    } else {
      // Numbers, booleans, dates (which may hold one blank): up to what ends a value.
      const std::size_t start = p_;
      while (!at_end() && peek() != ',' && peek() != ']' && peek() != '}' && peek() != '#' &&
             peek() != '\n' && peek() != '\r')
        ++p_;
      if (p_ == start) throw Unfollowable{};
    }
  }

  // key = value in a table at `depth`: the key's parts other than the last are tables.
  void key_value(long depth) {
    const long parts = key(depth);
    skip_blank();
    if (peek() != '=') throw Unfollowable{};
    ++p_;
    value(depth + parts - 1);
  }

  void document() {
    long table_depth = 0;
    for (;;) {
      skip_space();
      if (at_end()) return;
      if (peek() == '[') {
        const bool array = peek(1) == '[';
        p_ += array ? 2 : 1;
        table_depth = key(0) + (array ? 1 : 0);  // [[a.b]]: b is an array of tables
        check(table_depth);
        skip_blank();
        if (peek() != ']' || (array && peek(1) != ']')) throw Unfollowable{};
        p_ += array ? 2 : 1;
      } else {
        key_value(table_depth);
      }
      end_of_line();
    }
  }

  std::string_view t_;
  const std::string& source_;
  std::size_t p_ = 0;
  long line_ = 1;
};

}  // namespace

void check_toml_depth(std::string_view text, const std::string& source) {
  DepthScan(text, source).run();
}

}  // namespace hjtab::hjb
