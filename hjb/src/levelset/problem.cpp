// Level-set problem validation, result conversion to Table/TableSet, gradient and time helpers.
#include "hjtab/hjb/levelset/problem.hpp"

#include <cmath>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/solver.hpp"

namespace hjtab::hjb::levelset {

std::vector<Boundary> LevelSetProblem::resolved_boundary() const {
  if (!boundary.empty()) return boundary;
  std::vector<Boundary> b;
  for (const Axis& a : grid.axes())
    b.push_back(a.periodic ? Boundary::kPeriodic : Boundary::kExtrapolateAway);
  return b;
}

void LevelSetProblem::validate() const {
  auto bad = [](const std::string& m) { throw Error(ErrorCode::kInvalidArgument, m); };
  if (grid.ndim() == 0) bad("levelset problem: the grid has no axes");
  const std::size_t nodes = slab_nodes ? slab_nodes : grid.size();
  if (slab_first + nodes > grid.size())
    bad("levelset slab: nodes " + std::to_string(slab_first) + " + " + std::to_string(nodes) +
        " exceed the grid's " + std::to_string(grid.size()));
  if (target.size() != nodes)
    bad("levelset target: found " + std::to_string(target.size()) + " values, expected " +
        std::to_string(nodes) + " (one per node)");
  if (!obstacle.empty() && obstacle.size() != nodes)
    bad("levelset obstacle: found " + std::to_string(obstacle.size()) + " values, expected " +
        std::to_string(nodes) + " or none");
  if (!boundary.empty() && boundary.size() != grid.ndim())
    bad("levelset boundary: found " + std::to_string(boundary.size()) + " entries, expected " +
        std::to_string(grid.ndim()) + " (one per axis)");
  const std::vector<Boundary> b = resolved_boundary();
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    if (a.n < 4)
      bad("levelset axis '" + a.name + "': found n = " + std::to_string(a.n) +
          ", expected n >= 4 for the derivative stencils");
    if ((b[k] == Boundary::kPeriodic) != a.periodic)
      bad("levelset boundary of axis '" + a.name + "': found '" + std::string(to_string(b[k])) +
          "' on a " + (a.periodic ? "periodic" : "non-periodic") +
          " axis, expected periodic exactly for periodic axes");
  }
  for (std::size_t i = 0; i < target.size(); ++i)
    if (!std::isfinite(target[i]))
      bad("levelset target: value " + std::to_string(i) + " is not finite");
  for (std::size_t i = 0; i < obstacle.size(); ++i)
    if (!std::isfinite(obstacle[i]))
      bad("levelset obstacle: value " + std::to_string(i) + " is not finite");
}

TableSet LevelSetResult::to_table_set(const std::string& extra_metadata_json) const {
  const std::string meta =
      "{\"levelset\":" + summary.to_json() + ",\"spec\":" + extra_metadata_json + "}";
  const bool several = times.size() > 1;
  TableSet set(grid, several ? std::vector<std::string>{"t"} : std::vector<std::string>{});
  set.metadata_json = meta;
  for (std::size_t k = 0; k < times.size(); ++k)
    set.add(several ? std::vector<double>{times[k]} : std::vector<double>{},
            Table(grid, values[k], "{\"t\":" + std::to_string(times[k]) + "}"));
  return set;
}

Table LevelSetResult::time_to_reach_table(double unreached) const {
  if (time_to_reach.size() != grid.size())
    throw Error(ErrorCode::kInvalidArgument,
                "time_to_reach_table: the solve did not record the time to reach "
                "(set LevelSetOptions::time_to_reach)");
  std::vector<double> v(time_to_reach);
  for (double& t : v)
    if (!std::isfinite(t)) t = unreached;
  return Table(grid, std::move(v),
               "{\"quantity\":\"time_to_reach\",\"unreached\":" + std::to_string(unreached) + "}");
}

std::vector<double> gradient_at(const Table& table, std::span<const double> x) {
  const Grid& g = table.grid;
  const std::size_t d = g.ndim();
  if (x.size() != d)
    throw Error(ErrorCode::kInvalidArgument, "gradient_at: found a point of " +
                                                 std::to_string(x.size()) +
                                                 " coordinates, expected " + std::to_string(d));
  const Location loc = g.locate(x);
  std::vector<double> grad(d, 0.0);
  std::vector<std::size_t> idx(d);
  for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
    double w = 1.0;
    for (std::size_t a = 0; a < d; ++a) {
      const bool up = (corner >> a) & 1U;
      idx[a] = up ? loc.upper[a] : loc.lower[a];
      w *= up ? loc.weight[a] : 1.0 - loc.weight[a];
    }
    if (w == 0.0) continue;
    const std::size_t f = g.flat_index(idx);
    for (std::size_t a = 0; a < d; ++a) {
      const Axis& ax = g.axis(a);
      const std::size_t i = idx[a], s = g.stride(a), n = ax.n;
      const double h = ax.spacing();
      double deriv;
      if (ax.periodic) {
        const std::size_t ip = (i + 1) % n, im = (i + n - 1) % n;
        deriv = (table.values[f + ip * s - i * s] - table.values[f + im * s - i * s]) / (2 * h);
      } else if (i == 0) {
        deriv = (table.values[f + s] - table.values[f]) / h;
      } else if (i == n - 1) {
        deriv = (table.values[f] - table.values[f - s]) / h;
      } else {
        deriv = (table.values[f + s] - table.values[f - s]) / (2 * h);
      }
      grad[a] += w * deriv;
    }
  }
  return grad;
}

namespace detail {

void check_dims(const Grid& g, std::size_t dims, std::string_view model) {
  if (g.ndim() != dims)
    throw Error(ErrorCode::kInvalidArgument, "levelset model '" + std::string(model) +
                                                 "': the grid has " + std::to_string(g.ndim()) +
                                                 " axes, expected " + std::to_string(dims));
}

int stages_of(Integrator integrator) {
  return integrator == Integrator::kEuler ? 1 : (integrator == Integrator::kRk2 ? 2 : 3);
}

std::vector<double> march_times(const LevelSetOptions& opt) {
  std::vector<double> t = opt.output_times;
  if (t.empty() || t.back() < opt.final_time) t.push_back(opt.final_time);
  return t;
}

}  // namespace detail
}  // namespace hjtab::hjb::levelset
