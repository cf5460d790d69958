// What the .mat reader and writer share: matio handles that free themselves, the format error
// naming the file, element counts and helperOC's names of a time parameter.
#pragma once
#include <matio.h>

#include <memory>
#include <string>

#include "hjtab/error.hpp"

namespace hjtab::formats::mat_detail {

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;
struct MatClose {
  void operator()(mat_t* m) const { Mat_Close(m); }
};

[[noreturn]] inline void fail(const std::string& file, const std::string& what) {
  throw Error(ErrorCode::kFormat, file + ": " + what);
}

inline std::size_t numel(const matvar_t* v) {
  std::size_t n = 1;
  for (int k = 0; k < v->rank; ++k) n *= v->dims[k];
  return n;
}

inline bool is_time_name(const std::string& s) { return s == "t" || s == "time" || s == "tau"; }

}  // namespace hjtab::formats::mat_detail
