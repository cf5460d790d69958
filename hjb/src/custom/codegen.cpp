// The C source of a custom model's dynamics: each tree written as it was parsed, fully
// parenthesised, so the compiled arithmetic is the parsed arithmetic (and a built-in C++ model
// written the same way gives the same bits).
#include <cmath>
#include <cstdio>
#include <string>

#include "hjtab/hjb/custom/compile.hpp"

namespace hjtab::hjb::custom {

namespace {

std::string literal(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", std::abs(v));
  std::string s = b;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return std::signbit(v) ? "(-" + s + ")" : s;
}

const char* cmp_c(Cmp c) {
  switch (c) {
    case Cmp::kLt: return " < ";
    case Cmp::kLe: return " <= ";
    case Cmp::kGt: return " > ";
    case Cmp::kGe: return " >= ";
    case Cmp::kEq: return " == ";
    case Cmp::kNe: return " != ";
  }
  return " < ";
}

// x^n for a small integer n as repeated products (what x*x means); pow() otherwise.
std::string power_c(const std::string& base, const Expr& exponent, const std::string& ex) {
  if (exponent.op == Op::kNumber && exponent.value == 2.0) return "hj_sq(" + base + ")";
  if (exponent.op == Op::kNumber && exponent.value == 3.0) return "hj_cube(" + base + ")";
  return "pow(" + base + ", " + ex + ")";
}

std::string emit(const Expr& e) {
  auto a = [&](std::size_t k) { return emit(*e.args[k]); };
  switch (e.op) {
    case Op::kNumber: return literal(e.value);
    case Op::kVar: {
      static const char* const kArray[] = {"x", "u", "d", "p"};
      return std::string(kArray[static_cast<int>(e.kind)]) + "[" + std::to_string(e.index) + "]";
    }
    case Op::kNeg: return "(-" + a(0) + ")";
    case Op::kAdd: return "(" + a(0) + " + " + a(1) + ")";
    case Op::kSub: return "(" + a(0) + " - " + a(1) + ")";
    case Op::kMul: return "(" + a(0) + " * " + a(1) + ")";
    case Op::kDiv: return "(" + a(0) + " / " + a(1) + ")";
    case Op::kPow: return power_c(a(0), *e.args[1], a(1));
    case Op::kIf: return "(" + a(0) + " ? " + a(1) + " : " + a(2) + ")";
    case Op::kCmp: return "(" + a(0) + cmp_c(e.cmp) + a(1) + ")";
    case Op::kCall: break;
  }
  if (e.fn == Fn::kPow) return power_c(a(0), *e.args[1], a(1));
  std::string name;
  for (const auto& f : functions())
    if (f.fn == e.fn) name = f.c_name;
  std::string out = name + "(";
  for (std::size_t k = 0; k < e.args.size(); ++k) out += (k ? ", " : "") + a(k);
  return out + ")";
}

}  // namespace

std::string generate_c(const std::vector<ExprPtr>& f) {
  std::string s =
      "/* hjtab custom model: generated, do not edit (hjb/src/custom/codegen.cpp) */\n"
      "#include <math.h>\n"
      "static inline double hj_min(double a, double b) { return b < a ? b : a; }\n"
      "static inline double hj_max(double a, double b) { return a < b ? b : a; }\n"
      "static inline double hj_sign(double a) { return (double)((a > 0) - (a < 0)); }\n"
      "static inline double hj_sq(double a) { return a * a; }\n"
      "static inline double hj_cube(double a) { return a * a * a; }\n"
      "void hjtab_f(const double* x, const double* u, const double* d, const double* p,\n"
      "             double* dx) {\n"
      "  (void)x; (void)u; (void)d; (void)p;\n";
  for (std::size_t i = 0; i < f.size(); ++i)
    s += "  dx[" + std::to_string(i) + "] = " + emit(*f[i]) + ";\n";
  return s + "}\n";
}

}  // namespace hjtab::hjb::custom
