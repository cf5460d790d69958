// Tables of a Custom model's f over the grid: per layer node (the non-translation axes) the
// affine pieces a, r_j B_j, r_l E_l, or f at every sample of the boxes.
#include "custom_tables.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "hjtab/error.hpp"

namespace hjtab::hjb::levelset::detail {
namespace {

using hjb::CompiledModel;

std::string point(const std::vector<hjb::CustomBox>& names, const double* v, std::size_t n) {
  std::ostringstream o;
  o.precision(6);
  o << "(";
  for (std::size_t k = 0; k < n; ++k)
    o << (k ? ", " : "") << (k < names.size() ? names[k].name : "?") << " = " << v[k];
  return o.str() + ")";
}

// f with every output checked: a NaN or Inf at a node is the user's expression, named with it.
struct Evaluator {
  const CompiledModel& m;
  std::size_t dim;
  void operator()(const double* x, const double* u, const double* d, double* out) const {
    m.dynamics(x, u, d, out);
    for (std::size_t k = 0; k < dim; ++k)
      if (!std::isfinite(out[k])) {
        const std::string expr =
            k < m.info.dynamics.size() ? " ('" + m.info.dynamics[k] + "')" : std::string();
        throw Error(ErrorCode::kNumerical,
                    "levelset model 'custom': dynamics." + m.info.states[k].name + expr + " is " +
                        (std::isnan(out[k]) ? "NaN" : out[k] > 0 ? "+Inf" : "-Inf") +
                        " at the grid node " +
                        point(m.info.states, x, dim) + " with controls " +
                        point(m.info.controls, u, m.control_dim()) +
                        (m.disturbance_dim() ? " and disturbances " +
                                                   point(m.info.disturbances, d, m.disturbance_dim())
                                             : std::string()));
      }
  }
};

// Each entry of the affine record (a_k, the columns' k-th components) stored over the axes it
// varies along only: air3D's 9 entries per node become tables of at most one axis each, which
// stay in L1 instead of streaming 72 bytes a node. Equality is exact: an entry is collapsed on
// an axis only where it is the same number all along it.
void compress_entries(CustomTables& t, const std::vector<double>& vals, const Grid& g) {
  const std::size_t D = t.dim, w = t.width;
  t.entry_offset.assign(w, 0);
  t.entry_stride.assign(w * D, 0);
  auto pool = std::make_shared<std::vector<double>>();
  for (std::size_t e = 0; e < w; ++e) {
    std::vector<bool> dep(D, false);
    for (std::size_t k = 0; k < D; ++k) {
      if (!t.layer_stride[k]) continue;
      const std::size_t ls = t.layer_stride[k], n = g.axis(k).n;
      for (std::size_t L = 0; L < t.layers && !dep[k]; ++L) {
        const std::size_t L0 = L - ((L / ls) % n) * ls;
        dep[k] = vals[L * w + e] != vals[L0 * w + e];
      }
    }
    std::size_t size = 1;
    for (std::size_t k = D; k-- > 0;)
      if (dep[k]) {
        t.entry_stride[e * D + k] = size;
        size *= g.axis(k).n;
      }
    t.entry_offset[e] = pool->size();
    for (std::size_t i = 0; i < size; ++i) {
      std::size_t L = 0;
      for (std::size_t k = 0; k < D; ++k)
        if (dep[k]) L += ((i / t.entry_stride[e * D + k]) % g.axis(k).n) * t.layer_stride[k];
      pool->push_back(vals[L * w + e]);
    }
  }
  t.values = std::move(pool);
}

}  // namespace

void check_custom_tables_grid(const hjb::CompiledModel& m, const Grid& g) {
  const std::size_t D = m.state_dim();
  if (g.ndim() != D)
    throw Error(ErrorCode::kInvalidArgument,
                "levelset model 'custom': the grid has " + std::to_string(g.ndim()) +
                    " axes, the model has " + std::to_string(D) + " states");
  for (std::size_t k = 0; k < D; ++k) {
    const std::string& s = m.info.states[k].name;
    if (!s.empty() && !g.axis(k).name.empty() && s != g.axis(k).name)
      throw Error(ErrorCode::kInvalidArgument,
                  "levelset model 'custom': grid axis " + std::to_string(k) + " is '" +
                      g.axis(k).name + "', the model's state " + std::to_string(k) + " is '" + s +
                      "' (the axes are the states, in order)");
  }
}

std::vector<double> custom_box_samples(const std::vector<hjb::CustomBox>& box, std::size_t n,
                                std::size_t& count) {
  count = 1;
  std::vector<std::size_t> per(box.size());
  for (std::size_t j = 0; j < box.size(); ++j) {
    per[j] = box[j].lo == box[j].hi ? 1 : n;
    count *= per[j];
  }
  std::vector<double> out(count * box.size());
  for (std::size_t s = 0; s < count; ++s) {
    std::size_t r = s;
    for (std::size_t j = box.size(); j-- > 0;) {
      const std::size_t i = r % per[j];
      r /= per[j];
      const double t = per[j] == 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(n - 1);
      out[s * box.size() + j] = per[j] == 1 ? box[j].lo : box[j].lo + t * (box[j].hi - box[j].lo);
    }
  }
  return out;
}

CustomTables build_custom_tables(const Custom& model, const Grid& g) {
  if (!model.model || !model.model->f)
    throw Error(ErrorCode::kInvalidArgument, "levelset model 'custom': no compiled dynamics");
  const CompiledModel& m = *model.model;
  check_custom_tables_grid(m, g);
  CustomTables t;
  const std::size_t D = m.state_dim(), nu = m.control_dim(), nd = m.disturbance_dim();
  t.dim = D;
  t.nu = nu;
  t.nd = nd;
  t.sign = model.mode == ControlMode::kMin ? -1.0 : 1.0;
  t.model = model.model;
  for (std::size_t k = 0; k < D; ++k) {
    t.coords.emplace_back();
    for (std::size_t i = 0; i < g.axis(k).n; ++i) t.coords[k].push_back(g.axis(k).coordinate(i));
  }
  const auto translation = [&](std::size_t k) {
    return m.info.translation.size() == D && m.info.translation[k];
  };
  t.layer_stride.assign(D, 0);
  std::size_t run = 1;
  for (std::size_t k = D; k-- > 0;)
    if (!translation(k)) {
      t.layer_stride[k] = run;
      run *= g.axis(k).n;
    }
  t.layers = run;
  const Evaluator f{m, D};
  std::vector<double> x(D), dx(D), dy(D);
  auto layer_point = [&](std::size_t L, double* out) {
    for (std::size_t k = 0; k < D; ++k)
      out[k] = t.coords[k][t.layer_stride[k] ? (L / t.layer_stride[k]) % g.axis(k).n : 0];
  };

  std::vector<double> cu(nu), ru(nu), cd(nd), rd(nd);
  for (std::size_t j = 0; j < nu; ++j) {
    cu[j] = 0.5 * (m.info.controls[j].lo + m.info.controls[j].hi);
    ru[j] = 0.5 * (m.info.controls[j].hi - m.info.controls[j].lo);
  }
  for (std::size_t l = 0; l < nd; ++l) {
    cd[l] = 0.5 * (m.info.disturbances[l].lo + m.info.disturbances[l].hi);
    rd[l] = 0.5 * (m.info.disturbances[l].hi - m.info.disturbances[l].lo);
  }
  const double* d0 = nd ? cd.data() : nullptr;

  // A translation axis the model claims but f varies along would silently give wrong values:
  // every 61st node (and the last) is checked against its layer, one axis at a time.
  auto check_node = [&](std::size_t i) {
    g.node_coordinates(i, x);
    f(x.data(), cu.data(), d0, dx.data());
    for (std::size_t k = 0; k < D; ++k) {
      if (!translation(k)) continue;
      std::vector<double> y = x;
      y[k] = t.coords[k][0];
      f(y.data(), cu.data(), d0, dy.data());
      for (std::size_t c = 0; c < D; ++c)
        if (!(std::abs(dx[c] - dy[c]) <= 1e-12 * (1.0 + std::abs(dx[c]))))
          throw Error(ErrorCode::kInvalidArgument,
                      "levelset model 'custom': state '" + m.info.states[k].name +
                          "' is marked a translation axis, but dynamics." + m.info.states[c].name +
                          " changes along it: " + std::to_string(dx[c]) + " at " +
                          point(m.info.states, x.data(), D) + ", " + std::to_string(dy[c]) +
                          " at " + point(m.info.states, y.data(), D));
    }
  };
  if (t.layers < g.size()) {
    for (std::size_t i = 0; i < g.size(); i += 61) check_node(i);
    check_node(g.size() - 1);
  }

  const bool affine = m.info.affine_in_u && (nd == 0 || m.info.affine_in_d);
  if (!affine) t.why_sampled = "f is not affine in the controls and disturbances";
  if (affine) {
    t.width = D * (1 + nu + nd);
    auto vals = std::make_shared<std::vector<double>>(t.layers * t.width);
    std::vector<double> fu(nu * D), fd(nd * D), u(nu), d(nd), far(D);
    // Column r_j B_j from the far step c + 2^64 r_j: (f(far) - a) / 2^64 rounds at an ulp of
    // r_j B_j, where f(c + r_j) - a rounds at an ulp of a (air3D's column then holds y exactly,
    // as the built-in's Hamiltonian does). The near step must agree, else f is not affine in it.
    constexpr double kFar = 18446744073709551616.0;
    auto column = [&](const double* a, const double* near, const double* fa, double* col,
                      const std::string& what) -> std::string {
      for (std::size_t k = 0; k < D; ++k) {
        const double n = near[k] - a[k], c = (fa[k] - a[k]) / kFar;
        if (!std::isfinite(fa[k])) {  // f overflows far out: the near column
          for (std::size_t q = 0; q < D; ++q) col[q] = near[q] - a[q];
          return {};
        }
        col[k] = c;
        if (!(std::abs(n - c) <= 1e-9 * (std::abs(near[k]) + std::abs(a[k]) + std::abs(c))))
          return "dynamics." + m.info.states[k].name + " is not affine in " + what;
      }
      return {};
    };
    bool sum_of_terms = false;  // some f_k has a column and another nonzero term (kAuto)
    for (std::size_t L = 0; L < t.layers && t.why_sampled.empty(); ++L) {
      layer_point(L, x.data());
      double* rec = vals->data() + L * t.width;
      f(x.data(), cu.data(), d0, rec);
      for (std::size_t j = 0; j < nu && t.why_sampled.empty(); ++j) {
        u = cu;
        u[j] += ru[j];
        f(x.data(), u.data(), d0, fu.data() + j * D);
        u[j] = cu[j] + kFar * ru[j];
        m.dynamics(x.data(), u.data(), d0, far.data());
        t.why_sampled = column(rec, fu.data() + j * D, far.data(), rec + D * (1 + j),
                               "control '" + m.info.controls[j].name + "'");
      }
      for (std::size_t l = 0; l < nd && t.why_sampled.empty(); ++l) {
        d = cd;
        d[l] += rd[l];
        f(x.data(), cu.data(), d.data(), fd.data() + l * D);
        d[l] = cd[l] + kFar * rd[l];
        m.dynamics(x.data(), cu.data(), d.data(), far.data());
        t.why_sampled = column(rec, fd.data() + l * D, far.data(), rec + D * (1 + nu + l),
                               "disturbance '" + m.info.disturbances[l].name + "'");
      }
      // Affine in u and in d separately still allows u_j d_l terms, which couple the min and
      // the max: f(u+, d+) - f(u+) - f(d+) + f must vanish (to 1e-10 of the values).
      for (std::size_t j = 0; j < nu && t.why_sampled.empty(); ++j)
        for (std::size_t l = 0; l < nd && t.why_sampled.empty(); ++l) {
          u = cu;
          u[j] += ru[j];
          d = cd;
          d[l] += rd[l];
          f(x.data(), u.data(), d.data(), dx.data());
          for (std::size_t k = 0; k < D; ++k) {
            const double c = dx[k] - fu[j * D + k] - fd[l * D + k] + rec[k];
            const double s = std::abs(dx[k]) + std::abs(fu[j * D + k]) +
                             std::abs(fd[l * D + k]) + std::abs(rec[k]);
            if (!(std::abs(c) <= 1e-10 * s))
              t.why_sampled = "dynamics." + m.info.states[k].name + " has a product of control '" +
                              m.info.controls[j].name + "' and disturbance '" +
                              m.info.disturbances[l].name + "'";
          }
        }
      for (std::size_t k = 0; k < D && !sum_of_terms; ++k) {
        std::size_t terms = rec[k] != 0.0, columns = 0;
        for (std::size_t c = 0; c < nu + nd; ++c) columns += rec[D * (1 + c) + k] != 0.0;
        sum_of_terms = columns >= 1 && terms + columns >= 2;
      }
    }
    if (t.why_sampled.empty()) {
      t.kind = CustomTables::Kind::kAffine;
      compress_entries(t, *vals, g);
      t.costate = model.options.alpha == CustomAlpha::kCostate ||
                  (model.options.alpha == CustomAlpha::kAuto && sum_of_terms);
      return t;
    }
  }

  // Sampled: the product of the boxes' samples; f stored per layer while it fits the bound.
  t.kind = CustomTables::Kind::kSampled;
  const std::size_t n = std::max<std::size_t>(2, model.options.samples_per_axis);
  t.u_samples = custom_box_samples(m.info.controls, n, t.u_count);
  t.d_samples = custom_box_samples(m.info.disturbances, n, t.d_count);
  t.width = t.u_count * t.d_count * D;
  const double bytes = static_cast<double>(t.layers) * static_cast<double>(t.width) * 8.0;
  const bool store = bytes <= static_cast<double>(model.options.table_memory_bytes);
  auto vals = std::make_shared<std::vector<double>>(store ? t.layers * t.width : 0);
  auto alpha = std::make_shared<std::vector<double>>(t.layers * D, 0.0);
  for (std::size_t L = 0; L < t.layers; ++L) {
    layer_point(L, x.data());
    double* a = alpha->data() + L * D;
    for (std::size_t s = 0; s < t.u_count; ++s)
      for (std::size_t q = 0; q < t.d_count; ++q) {
        double* out = store ? vals->data() + L * t.width + (s * t.d_count + q) * D : dx.data();
        f(x.data(), t.u_samples.data() + s * nu, nd ? t.d_samples.data() + q * nd : nullptr, out);
        for (std::size_t k = 0; k < D; ++k) a[k] = std::max(a[k], std::abs(out[k]));
      }
  }
  t.values = std::move(vals);
  t.alpha = std::move(alpha);
  return t;
}

}  // namespace hjtab::hjb::levelset::detail
