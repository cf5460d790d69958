// A CompiledModel as a semi-Lagrangian Model (CustomModel<D, C, Dd>) and the dispatcher from a
// model's runtime sizes to the few shapes the solvers are instantiated for.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/compiled_model.hpp"
#include "hjtab/hjb/model.hpp"

// The (states, controls, disturbances) shapes a custom model may have, per state count; each
// is one SL solver instantiation (src/custom/sl_shapes_d*.cpp, one file per state count) and
// one of sl_entry.cpp's spec readers, so the list holds the built-ins' shapes and the games of
// docs/spec.md, not every combination (a shape costs about 3 s of compile time).
#define HJTAB_CUSTOM_SHAPES_D2(X) X(2, 1, 0) X(2, 2, 0) X(2, 1, 1) X(2, 2, 2)
#define HJTAB_CUSTOM_SHAPES_D3(X) \
  X(3, 1, 0) X(3, 2, 0) X(3, 3, 0) X(3, 1, 1) X(3, 1, 2) X(3, 2, 1) X(3, 2, 2)
#define HJTAB_CUSTOM_SHAPES_D4(X) X(4, 1, 0) X(4, 2, 0) X(4, 2, 1)
#define HJTAB_CUSTOM_SHAPES_D5(X) X(5, 2, 0)
#define HJTAB_CUSTOM_SHAPES_D6(X) X(6, 2, 0)
#define HJTAB_CUSTOM_SHAPES(X)                                                       \
  HJTAB_CUSTOM_SHAPES_D2(X) HJTAB_CUSTOM_SHAPES_D3(X) HJTAB_CUSTOM_SHAPES_D4(X) \
  HJTAB_CUSTOM_SHAPES_D5(X) HJTAB_CUSTOM_SHAPES_D6(X)

namespace hjtab::hjb {

// The model for a table's metadata (spec_reader.hpp).
std::string custom_model_json(const CustomModelInfo& info);

namespace detail {
inline constexpr std::array<std::string_view, 8> kCustomStates{"s0", "s1", "s2", "s3",
                                                               "s4", "s5", "s6", "s7"};
inline constexpr std::array<std::string_view, 8> kCustomControls{"u0", "u1", "u2", "u3",
                                                                 "u4", "u5", "u6", "u7"};
template <std::size_t N>
constexpr std::array<std::string_view, N> first_names(const std::array<std::string_view, 8>& a) {
  std::array<std::string_view, N> out{};
  for (std::size_t k = 0; k < N; ++k) out[k] = a[k];
  return out;
}
// kDisturbanceDim exists only for a game (model.hpp: absent means none).
template <std::size_t Dd>
struct CustomGame {
  static constexpr std::size_t kDisturbanceDim = Dd;
};
template <>
struct CustomGame<0> {};
}  // namespace detail

// Static names cannot come from a spec, so kStateNames / kControlNames are placeholders
// ("s0", "u0", ...); the spec's names are state_names() / control_names() and the compiled
// model's info. Translation axes are known at run time: translation_axes() (foot_table.hpp).
template <std::size_t D, std::size_t C, std::size_t Dd>
class CustomModel : public detail::CustomGame<Dd> {
 public:
  static constexpr std::string_view kName = "custom";
  static constexpr std::size_t kStateDim = D;
  static constexpr std::size_t kControlDim = C;
  static constexpr bool kSe2Invariant = false;  // not known at compile time; see info.se2_axes
  static constexpr std::array<int, 3> kSe2Axes = kNoSe2Axes;
  static constexpr std::array<std::string_view, D> kStateNames =
      detail::first_names<D>(detail::kCustomStates);
  static constexpr std::array<std::string_view, C> kControlNames =
      detail::first_names<C>(detail::kCustomControls);

  explicit CustomModel(std::shared_ptr<const CompiledModel> m) : m_(std::move(m)) {
    const CustomModelInfo& in = m_->info;
    if (in.states.size() != D || in.controls.size() != C || in.disturbances.size() != Dd ||
        !m_->f)
      throw Error(ErrorCode::kInvalidArgument, "CustomModel: a compiled model of another shape");
    f_ = m_->f;
    p_ = in.parameter_values.data();
    for (std::size_t k = 0; k < C; ++k) lo_[k] = in.controls[k].lo, hi_[k] = in.controls[k].hi;
    for (std::size_t k = 0; k < Dd; ++k) {
      dlo_[k] = in.disturbances[k].lo, dhi_[k] = in.disturbances[k].hi;
      dmid_[k] = 0.5 * (dlo_[k] + dhi_[k]);
    }
    for (std::size_t k = 0; k < D; ++k) translation_[k] = in.translation[k];
  }

  // f(x, u) with the disturbance at its box center (none: d is not read).
  void dynamics(const double* x, const double* u, double* dx) const {
    f_(x, u, Dd ? dmid_.data() : nullptr, p_, dx);
  }
  void dynamics(const double* x, const double* u, const double* d, double* dx) const
    requires(Dd > 0)
  {
    f_(x, u, d, p_, dx);
  }
  std::array<double, C> control_lower() const { return lo_; }
  std::array<double, C> control_upper() const { return hi_; }
  std::array<double, Dd> disturbance_lower() const requires(Dd > 0) { return dlo_; }
  std::array<double, Dd> disturbance_upper() const requires(Dd > 0) { return dhi_; }
  double lipschitz_bound() const { return m_->info.lipschitz_bound; }
  double speed_bound() const { return m_->info.speed_bound; }
  bool se2_invariant() const { return false; }
  std::array<bool, D> translation_axes() const { return translation_; }

  std::vector<std::string> state_names() const {
    std::vector<std::string> out;
    for (const auto& b : m_->info.states) out.push_back(b.name);
    return out;
  }
  const CompiledModel& compiled() const { return *m_; }
  std::string metadata_json() const { return custom_model_json(m_->info); }

 private:
  std::shared_ptr<const CompiledModel> m_;
  CompiledDynamics f_ = nullptr;
  const double* p_ = nullptr;
  std::array<double, C> lo_{}, hi_{};
  std::array<double, Dd> dlo_{}, dhi_{}, dmid_{};
  std::array<bool, D> translation_{};
};

// Calls fn(CustomModel<D, C, Dd>) for the model's shape; throws (kUnsupported) for a shape
// outside HJTAB_CUSTOM_SHAPES, listing them, after `what` (e.g. "spec.toml: field 'model'").
std::string custom_shapes_text();
template <class Fn>
void with_custom_model(const CompiledModel& m, Fn&& fn, const std::string& what = "") {
  const auto shared = std::make_shared<const CompiledModel>(m);
  const std::size_t d = m.state_dim(), c = m.control_dim(), dd = m.disturbance_dim();
#define HJTAB_CUSTOM_CASE(D, C, Dd)                  \
  if (d == D && c == C && dd == Dd) {                \
    fn(CustomModel<D, C, Dd>(shared));               \
    return;                                          \
  }
#ifndef HJTAB_NO_CUSTOM_SOLVERS  // the fuzz build reads custom models but solves none
  HJTAB_CUSTOM_SHAPES(HJTAB_CUSTOM_CASE)
#else
  (void)fn;
  throw Error(ErrorCode::kUnsupported, (what.empty() ? "" : what + ": ") +
                                           "this build solves no custom models (HJTAB_NO_CUSTOM_SOLVERS)");
#endif
#undef HJTAB_CUSTOM_CASE
  throw Error(ErrorCode::kUnsupported,
              (what.empty() ? "" : what + ": ") + "a custom model with " + std::to_string(d) + " states, " + std::to_string(c) +
                  " controls and " + std::to_string(dd) +
                  " disturbances: the solvers are built for (states, controls, disturbances) "
                  "in " + custom_shapes_text());
}

}  // namespace hjtab::hjb
