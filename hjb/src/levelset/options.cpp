// Level-set options: enum/string pairs, validation with field-naming messages, summary JSON.
#include "hjtab/hjb/levelset/options.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "hjtab/error.hpp"

namespace hjtab::hjb::levelset {
namespace {

template <class E, std::size_t N>
std::string_view name_of(const std::array<std::pair<E, std::string_view>, N>& names, E v) {
  for (const auto& [e, s] : names)
    if (e == v) return s;
  return "?";
}

template <class E, std::size_t N>
E parse_of(const std::array<std::pair<E, std::string_view>, N>& names, std::string_view s,
           std::string_view field) {
  for (const auto& [e, n] : names)
    if (n == s) return e;
  std::string expected;
  for (const auto& [e, n] : names) expected += (expected.empty() ? "" : ", ") + std::string(n);
  throw Error(ErrorCode::kInvalidArgument,
              std::string(field) + ": found '" + std::string(s) + "', expected one of " + expected);
}

template <class E, std::size_t N>
std::vector<std::string> names_of(const std::array<std::pair<E, std::string_view>, N>& names) {
  std::vector<std::string> out;
  for (const auto& [e, n] : names) out.emplace_back(n);
  return out;
}

constexpr std::array<std::pair<Scheme, std::string_view>, 5> kSchemes{
    {{Scheme::kUpwind1, "upwind1"},
     {Scheme::kEno2, "eno2"},
     {Scheme::kEno3, "eno3"},
     {Scheme::kWeno5, "weno5"},
     {Scheme::kUpwind1, "eno1"}}};
constexpr std::array<std::pair<Dissipation, std::string_view>, 4> kDissipations{
    {{Dissipation::kGlobal, "global"},
     {Dissipation::kLocal, "local"},
     {Dissipation::kLocalLocal, "local_local"},
     {Dissipation::kGlobalMax, "global_max"}}};
constexpr std::array<std::pair<Integrator, std::string_view>, 3> kIntegrators{
    {{Integrator::kEuler, "euler"}, {Integrator::kRk2, "rk2"}, {Integrator::kRk3, "rk3"}}};
constexpr std::array<std::pair<Boundary, std::string_view>, 3> kBoundaries{
    {{Boundary::kPeriodic, "periodic"},
     {Boundary::kExtrapolate, "extrapolate"},
     {Boundary::kExtrapolateAway, "extrapolate_away"}}};
constexpr std::array<std::pair<SetKind, std::string_view>, 2> kSets{
    {{SetKind::kReachSet, "brs"}, {SetKind::kReachTube, "brt"}}};
constexpr std::array<std::pair<TubeMethod, std::string_view>, 2> kTubeMethods{
    {{TubeMethod::kRestrictUpdate, "restrict_update"}, {TubeMethod::kMinOverTime, "min_over_time"}}};
constexpr std::array<std::pair<Precision, std::string_view>, 2> kPrecisions{
    {{Precision::kDouble, "double"}, {Precision::kFloat, "float"}}};

}  // namespace

std::string_view to_string(Scheme v) { return name_of(kSchemes, v); }
std::string_view to_string(Dissipation v) { return name_of(kDissipations, v); }
std::string_view to_string(Integrator v) { return name_of(kIntegrators, v); }
std::string_view to_string(Boundary v) { return name_of(kBoundaries, v); }
std::string_view to_string(SetKind v) { return name_of(kSets, v); }
std::string_view to_string(TubeMethod v) { return name_of(kTubeMethods, v); }
std::string_view to_string(Precision v) { return name_of(kPrecisions, v); }
Scheme parse_scheme(std::string_view s, std::string_view f) { return parse_of(kSchemes, s, f); }
Dissipation parse_dissipation(std::string_view s, std::string_view f) {
  return parse_of(kDissipations, s, f);
}
Integrator parse_integrator(std::string_view s, std::string_view f) {
  return parse_of(kIntegrators, s, f);
}
Boundary parse_boundary(std::string_view s, std::string_view f) {
  return parse_of(kBoundaries, s, f);
}
SetKind parse_set_kind(std::string_view s, std::string_view f) { return parse_of(kSets, s, f); }
TubeMethod parse_tube_method(std::string_view s, std::string_view f) {
  return parse_of(kTubeMethods, s, f);
}
Precision parse_precision(std::string_view s, std::string_view f) {
  return parse_of(kPrecisions, s, f);
}

std::vector<std::string> spellings(Scheme) { return names_of(kSchemes); }
std::vector<std::string> spellings(Dissipation) { return names_of(kDissipations); }
std::vector<std::string> spellings(Integrator) { return names_of(kIntegrators); }
std::vector<std::string> spellings(Boundary) { return names_of(kBoundaries); }
std::vector<std::string> spellings(SetKind) { return names_of(kSets); }
std::vector<std::string> spellings(TubeMethod) { return names_of(kTubeMethods); }
std::vector<std::string> spellings(Precision) { return names_of(kPrecisions); }

bool LevelSetOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(cfl > 0.0 && cfl <= 1.0))
    return fail("levelset.cfl: found " + std::to_string(cfl) + ", expected 0 < cfl <= 1");
  if (!(std::isfinite(final_time) && final_time > 0.0))
    return fail("levelset.final_time: found " + std::to_string(final_time) +
                ", expected a finite time > 0");
  for (std::size_t i = 0; i < output_times.size(); ++i) {
    const double t = output_times[i];
    if (!(t >= 0.0 && t <= final_time))
      return fail("levelset.output_times[" + std::to_string(i) + "]: found " + std::to_string(t) +
                  ", expected 0 <= t <= final_time = " + std::to_string(final_time));
    if (i > 0 && !(t > output_times[i - 1]))
      return fail("levelset.output_times[" + std::to_string(i) + "]: found " + std::to_string(t) +
                  ", expected strictly ascending times");
  }
  if (threads < 0)
    return fail("levelset.threads: found " + std::to_string(threads) + ", expected >= 0");
  return true;
}

void LevelSetOptions::validate() const {
  std::string why;
  if (!is_valid(&why)) throw Error(ErrorCode::kInvalidArgument, why);
}

std::string LevelSetSummary::to_json() const {
  std::ostringstream o;
  o.precision(17);
  o << "{\"solver\":\"levelset\",\"model\":\"" << model << "\",\"nodes\":" << nodes
    << ",\"steps\":" << steps << ",\"stages\":" << stages << ",\"threads\":" << threads
    << ",\"dt\":" << dt << ",\"wall_seconds\":" << wall_seconds
    << ",\"cpu_seconds\":" << cpu_seconds << ",\"node_steps_per_second\":" << node_steps_per_second
    << ",\"min_value\":" << min_value << ",\"negative_nodes\":" << negative_nodes << ",\"alpha\":[";
  for (std::size_t i = 0; i < alpha.size(); ++i) o << (i ? "," : "") << alpha[i];
  o << "]}";
  return o.str();
}

}  // namespace hjtab::hjb::levelset
