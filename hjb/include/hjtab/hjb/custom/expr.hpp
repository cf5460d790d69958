// The expression language of custom models (docs/spec.md "Custom models"): a tree parsed from
// the spec's dynamics strings, with the names it may use bound to states, controls, ... by index.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace hjtab::hjb::custom {

enum class Op { kNumber, kVar, kNeg, kAdd, kSub, kMul, kDiv, kPow, kCall, kIf, kCmp };
// The array a variable is read from in the generated C (x, u, d, p).
enum class VarKind { kState, kControl, kDisturbance, kParameter };
enum class Fn { kSin, kCos, kTan, kAtan2, kExp, kLog, kSqrt, kAbs, kMin, kMax, kTanh, kHypot,
                kSign, kPow };
enum class Cmp { kLt, kLe, kGt, kGe, kEq, kNe };

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

struct Expr {
  Op op = Op::kNumber;
  double value = 0.0;                // kNumber
  VarKind kind = VarKind::kState;    // kVar
  int index = 0;                     // kVar: position in its array
  Fn fn = Fn::kSin;                  // kCall
  Cmp cmp = Cmp::kLt;                // kCmp
  std::vector<ExprPtr> args;         // operands; kIf: condition (a kCmp), then, else
};

// The names an expression may use, per kind, in array order.
struct Names {
  std::vector<std::string> states, controls, disturbances, parameters;
};

// A function's spelling and argument count, for the parser, the C generator and messages.
struct FnInfo {
  Fn fn;
  const char* name;
  const char* c_name;
  int arity;
};
const std::vector<FnInfo>& functions();

// Parses `text`. Throws hjtab::Error (kInvalidSpec) as "<where>: syntax error at column N: ...",
// or "<where>: unknown name 'q' at column N (allowed: ...)", followed by the text and a caret
// line; `where` is e.g. "spec.toml: field 'model.dynamics.x'".
ExprPtr parse(const std::string& text, const Names& names, const std::string& where);

ExprPtr number(double v);
ExprPtr variable(VarKind kind, int index);
ExprPtr unary(Op op, ExprPtr a);
ExprPtr binary(Op op, ExprPtr a, ExprPtr b);
ExprPtr call(Fn fn, std::vector<ExprPtr> args);
ExprPtr conditional(ExprPtr cond, ExprPtr a, ExprPtr b);
ExprPtr compare(Cmp cmp, ExprPtr a, ExprPtr b);

}  // namespace hjtab::hjb::custom
