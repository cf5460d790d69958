// Recursive-descent parser of the custom-model expression language (docs/spec.md): precedence
// comparison < + - < * / < unary minus < ^ (right-associative), calls and if(cond, a, b).
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/expr.hpp"

namespace hjtab::hjb::custom {

const std::vector<FnInfo>& functions() {
  static const std::vector<FnInfo> kFunctions = {
      {Fn::kSin, "sin", "sin", 1},        {Fn::kCos, "cos", "cos", 1},
      {Fn::kTan, "tan", "tan", 1},        {Fn::kAtan2, "atan2", "atan2", 2},
      {Fn::kExp, "exp", "exp", 1},        {Fn::kLog, "log", "log", 1},
      {Fn::kSqrt, "sqrt", "sqrt", 1},     {Fn::kAbs, "abs", "fabs", 1},
      {Fn::kMin, "min", "hj_min", 2},     {Fn::kMax, "max", "hj_max", 2},
      {Fn::kTanh, "tanh", "tanh", 1},     {Fn::kHypot, "hypot", "hypot", 2},
      {Fn::kSign, "sign", "hj_sign", 1},  {Fn::kPow, "pow", "pow", 2},
  };
  return kFunctions;
}

ExprPtr number(double v) {
  auto e = std::make_shared<Expr>();
  e->op = Op::kNumber;
  e->value = v;
  return e;
}
ExprPtr variable(VarKind kind, int index) {
  auto e = std::make_shared<Expr>();
  e->op = Op::kVar;
  e->kind = kind;
  e->index = index;
  return e;
}
ExprPtr unary(Op op, ExprPtr a) {
  auto e = std::make_shared<Expr>();
  e->op = op;
  e->args = {std::move(a)};
  return e;
}
ExprPtr binary(Op op, ExprPtr a, ExprPtr b) {
  auto e = std::make_shared<Expr>();
  e->op = op;
  e->args = {std::move(a), std::move(b)};
  return e;
}
ExprPtr call(Fn fn, std::vector<ExprPtr> args) {
  auto e = std::make_shared<Expr>();
  e->op = Op::kCall;
  e->fn = fn;
  e->args = std::move(args);
  return e;
}
ExprPtr conditional(ExprPtr cond, ExprPtr a, ExprPtr b) {
  auto e = std::make_shared<Expr>();
  e->op = Op::kIf;
  e->args = {std::move(cond), std::move(a), std::move(b)};
  return e;
}
ExprPtr compare(Cmp cmp, ExprPtr a, ExprPtr b) {
  auto e = std::make_shared<Expr>();
  e->op = Op::kCmp;
  e->cmp = cmp;
  e->args = {std::move(a), std::move(b)};
  return e;
}

namespace {

class Parser {
 public:
  Parser(const std::string& text, const Names& names, const std::string& where)
      : s_(text), names_(names), where_(where) {}

  ExprPtr run() {
    skip();
    if (pos_ >= s_.size()) fail(pos_, "empty expression, expected a formula such as \"v*cos(psi)\"");
    ExprPtr e = additive();
    skip();
    if (pos_ < s_.size()) {
      if (comparison_ahead())
        fail(pos_, "a comparison is allowed only as the first argument of if(cond, a, b)");
      fail(pos_, "unexpected '" + std::string(1, s_[pos_]) + "' after a complete expression");
    }
    return e;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw Error(ErrorCode::kInvalidSpec, where_ + ": syntax error at column " +
                                             std::to_string(at + 1) + ": " + what + caret(at));
  }
  std::string caret(std::size_t at) const {
    return "\n  " + s_ + "\n  " + std::string(at, ' ') + "^";
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  void expect(char c, const std::string& context) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return;
    }
    const std::string found =
        pos_ < s_.size() ? std::string(1, '\'').append(1, s_[pos_]).append(1, '\'') : "the end of the text";
    fail(pos_, "expected '" + std::string(1, c) + "' " + context + ", found " + found);
  }
  bool comparison_ahead() const {
    return pos_ < s_.size() && (s_[pos_] == '<' || s_[pos_] == '>' || s_[pos_] == '=' ||
                                (s_[pos_] == '!' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '='));
  }

  ExprPtr condition() {
    ExprPtr a = additive();
    skip();
    Cmp c;
    auto two = [&](char second) { return pos_ + 1 < s_.size() && s_[pos_ + 1] == second; };
    if (pos_ >= s_.size()) fail(pos_, "expected a comparison (< <= > >= == !=), found the end of the text");
    const std::size_t at = pos_;
    if (s_[pos_] == '<') c = two('=') ? Cmp::kLe : Cmp::kLt;
    else if (s_[pos_] == '>') c = two('=') ? Cmp::kGe : Cmp::kGt;
    else if (s_[pos_] == '=' && two('=')) c = Cmp::kEq;
    else if (s_[pos_] == '!' && two('=')) c = Cmp::kNe;
    else fail(pos_, "expected a comparison (< <= > >= == !=) in the condition of if(...)");
    pos_ += (c == Cmp::kLt || c == Cmp::kGt) ? 1 : 2;
    (void)at;
    ExprPtr b = additive();
    skip();
    if (comparison_ahead()) fail(pos_, "one comparison per condition: nest if(...) instead");
    return compare(c, std::move(a), std::move(b));
  }

  ExprPtr additive() {
    ExprPtr e = term();
    for (;;) {
      skip();
      if (eat('+')) e = binary(Op::kAdd, e, term());
      else if (eat('-')) e = binary(Op::kSub, e, term());
      else return e;
    }
  }
  ExprPtr term() {
    ExprPtr e = signed_factor();
    for (;;) {
      skip();
      if (eat('*')) e = binary(Op::kMul, e, signed_factor());
      else if (eat('/')) e = binary(Op::kDiv, e, signed_factor());
      else return e;
    }
  }
  // -x^2 is -(x^2), as in mathematics; 2^-1 is allowed.
  ExprPtr signed_factor() {
    if (eat('-')) return unary(Op::kNeg, signed_factor());
    if (eat('+')) return signed_factor();
    return power();
  }
  ExprPtr power() {
    ExprPtr base = primary();
    if (eat('^')) return binary(Op::kPow, base, signed_factor());
    return base;
  }
  ExprPtr primary() {
    skip();
    if (pos_ >= s_.size()) fail(pos_, "expected a number, a name or '(', found the end of the text");
    const char c = s_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return numeral();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    if (eat('(')) {
      ExprPtr e = additive();
      skip();
      if (comparison_ahead())
        fail(pos_, "a comparison is allowed only as the first argument of if(cond, a, b)");
      expect(')', "to close the parenthesis");
      return e;
    }
    fail(pos_, "expected a number, a name or '(', found '" + std::string(1, c) + "'");
  }
  ExprPtr numeral() {
    const std::size_t at = pos_;
    std::size_t end = pos_;
    while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end]))) ++end;
    if (end < s_.size() && s_[end] == '.') ++end;
    while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end]))) ++end;
    if (end < s_.size() && (s_[end] == 'e' || s_[end] == 'E')) {
      std::size_t k = end + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) {
        end = k;
        while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end]))) ++end;
      }
    }
    const std::string text = s_.substr(at, end - at);
    if (text == ".") fail(at, "expected a number, found '.'");
    char* stop = nullptr;
    const double v = std::strtod(text.c_str(), &stop);
    if (stop != text.c_str() + text.size()) fail(at, "malformed number '" + text + "'");
    if (!std::isfinite(v)) fail(at, "the number '" + text + "' is out of range of a double");
    pos_ = end;
    if (pos_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      fail(pos_, "a name right after the number '" + text + "' (a '*' missing?)");
    return number(v);
  }
  ExprPtr name() {
    const std::size_t at = pos_;
    while (pos_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      ++pos_;
    const std::string id = s_.substr(at, pos_ - at);
    skip();
    if (pos_ < s_.size() && s_[pos_] == '(') return call_of(id, at);
    auto find = [&](const std::vector<std::string>& list, VarKind kind) -> ExprPtr {
      for (std::size_t k = 0; k < list.size(); ++k)
        if (list[k] == id) return variable(kind, static_cast<int>(k));
      return nullptr;
    };
    if (ExprPtr e = find(names_.states, VarKind::kState)) return e;
    if (ExprPtr e = find(names_.controls, VarKind::kControl)) return e;
    if (ExprPtr e = find(names_.disturbances, VarKind::kDisturbance)) return e;
    if (ExprPtr e = find(names_.parameters, VarKind::kParameter)) return e;
    if (id == "pi") return number(std::numbers::pi);
    for (const auto& f : functions())
      if (id == f.name)
        fail(pos_, "the function '" + id + "' needs its arguments: " + id + "(...)");
    throw Error(ErrorCode::kInvalidSpec, where_ + ": unknown name '" + id + "' at column " +
                                             std::to_string(at + 1) + "; allowed: " + allowed() +
                                             caret(at));
  }
  ExprPtr call_of(const std::string& id, std::size_t at) {
    expect('(', "after the function name");
    if (id == "if") {
      ExprPtr c = condition();
      expect(',', "after the condition of if(cond, a, b)");
      ExprPtr a = additive();
      expect(',', "between the two values of if(cond, a, b)");
      ExprPtr b = additive();
      expect(')', "to close if(cond, a, b)");
      return conditional(std::move(c), std::move(a), std::move(b));
    }
    const FnInfo* info = nullptr;
    for (const auto& f : functions())
      if (id == f.name) info = &f;
    if (!info) {
      std::string list = "if";
      for (const auto& f : functions()) list += std::string(", ") + f.name;
      throw Error(ErrorCode::kInvalidSpec, where_ + ": unknown function '" + id + "' at column " +
                                               std::to_string(at + 1) + "; allowed: " + list +
                                               caret(at));
    }
    std::vector<ExprPtr> args;
    skip();
    if (!(pos_ < s_.size() && s_[pos_] == ')')) {
      args.push_back(additive());
      while (eat(',')) args.push_back(additive());
    }
    skip();
    if (comparison_ahead())
      fail(pos_, "a comparison is allowed only as the first argument of if(cond, a, b)");
    expect(')', "to close " + id + "(...)");
    if (static_cast<int>(args.size()) != info->arity)
      fail(at, id + "(...) takes " + std::to_string(info->arity) + " argument" +
                   (info->arity == 1 ? "" : "s") + ", found " + std::to_string(args.size()));
    return call(info->fn, std::move(args));
  }
  std::string allowed() const {
    std::string out;
    auto add = [&](const char* what, const std::vector<std::string>& list) {
      if (list.empty()) return;
      out += (out.empty() ? "" : "; ") + std::string(what);
      for (std::size_t k = 0; k < list.size(); ++k) out += (k ? ", " : " ") + list[k];
    };
    add("states", names_.states);
    add("controls", names_.controls);
    add("disturbances", names_.disturbances);
    add("parameters", names_.parameters);
    out += (out.empty() ? "" : "; ") + std::string("constant pi; functions if");
    for (const auto& f : functions()) out += std::string(", ") + f.name;
    return out;
  }

  const std::string& s_;
  const Names& names_;
  const std::string& where_;
  std::size_t pos_ = 0;
};

}  // namespace

ExprPtr parse(const std::string& text, const Names& names, const std::string& where) {
  return Parser(text, names, where).run();
}

}  // namespace hjtab::hjb::custom
