// The current schedule and the current's situation parameters (sim/include/hjtab/sim/current.hpp).
#include "hjtab/sim/current.hpp"

#include <toml++/toml.h>

#include <cmath>

#include "hjtab/error.hpp"

namespace hjtab::sim {

std::array<double, 2> current_at(const Scenario& sc, double t) {
  std::array<double, 2> w = sc.current;
  for (const auto& c : sc.current_schedule)
    if (c.t <= t) w = c.current;
  return w;
}

SituationParams::SituationParams(const Scenario& sc, const hjt_table* table,
                                 const std::string& table_name) {
  const toml::table spec = toml::parse(sc.table_toml);  // parsed before: it is valid TOML
  const std::uint32_t n = hjt_param_count(table);
  const std::uint32_t situations = hjt_situation_count(table);
  kinds_.assign(n, kOther);
  fixed_.assign(n, 0.0);
  swept_.assign(n, {});
  std::vector<double> p(n);
  for (std::uint32_t s = 0; s < situations; ++s) {
    hjt_situation_params(table, s, p.data());
    for (std::uint32_t k = 0; k < n; ++k) swept_[k].push_back(p[k]);
  }
  for (std::uint32_t k = 0; k < n; ++k) fixed_[k] = swept_[k].empty() ? 0.0 : swept_[k][0];
  const toml::array* sweeps = spec["sweep"].as_array();
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::string name = hjt_param_name(table, k);
    std::string key;
    if (sweeps)
      for (const auto& e : *sweeps)
        if (const toml::table* t = e.as_table()) {
          const std::string sk = (*t)["key"].value_or(std::string());
          if ((*t)["name"].value_or(sk) == name) key = sk;
        }
    if (key.empty())
      throw Error(ErrorCode::kInvalidArgument,
                  table_name + ": its situation parameter '" + name + "' is no [[table.sweep]] of " +
                      sc.source.string() + ": the controller cannot express a current in it");
    kinds_[k] = key == "model.current_speed"       ? kSpeed
                : key == "model.current_direction" ? kDirection
                : key == "model.current[0]"        ? kX
                : key == "model.current[1]"        ? kY
                                                   : kOther;
    any_ = any_ || kinds_[k] != kOther;
  }
}

std::vector<double> SituationParams::operator()(const std::array<double, 2>& w) const {
  std::vector<double> out = fixed_;
  for (std::size_t k = 0; k < kinds_.size(); ++k) switch (kinds_[k]) {
      case kSpeed: out[k] = std::hypot(w[0], w[1]); break;
      case kX: out[k] = w[0]; break;
      case kY: out[k] = w[1]; break;
      case kDirection: {
        // Directions are periodic, the parameter distance is not: take the turn nearest a
        // swept direction.
        const double d = std::atan2(w[1], w[0]) * 180.0 / M_PI;
        double best = d, gap = INFINITY;
        for (double s : swept_[k]) {
          const double c = d + 360.0 * std::round((s - d) / 360.0);
          if (std::abs(c - s) < gap) gap = std::abs(c - s), best = c;
        }
        out[k] = best;
        break;
      }
      case kOther: break;
    }
  return out;
}

}  // namespace hjtab::sim
