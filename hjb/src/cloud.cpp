// Cloud generation: the alphabet, every control sequence from every family reference, the layout.
#include "hjtab/hjb/cloud.hpp"

#include <cstring>

#include "hjtab/hjb/models.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::hjb {

namespace {

[[noreturn]] void bad(const std::string& what) { throw Error(ErrorCode::kInvalidSpec, "cloud: " + what); }
[[noreturn]] void non_finite(const std::string& what) {
  throw Error(ErrorCode::kNumerical, "cloud: " + what);
}

template <class T>
void put(std::vector<unsigned char>& out, const T* p, std::size_t count) {
  if (count == 0) return;
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));  // resize + memcpy: GCC 12 misreports insert of raw bytes
  std::memcpy(out.data() + at, p, count * sizeof(T));
}

}  // namespace

std::vector<std::vector<double>> cloud_alphabet(const std::vector<double>& lower,
                                                const std::vector<double>& upper,
                                                const CloudOptions& o) {
  const std::size_t m = lower.size();
  if (!o.alphabet.empty()) {
    for (const auto& u : o.alphabet) {
      if (u.size() != m) bad("alphabet entry has " + std::to_string(u.size()) + " controls, expected " + std::to_string(m));
      for (std::size_t k = 0; k < m; ++k)
        if (!(u[k] >= lower[k] - 1e-12 && u[k] <= upper[k] + 1e-12))
          bad("alphabet control " + std::to_string(k) + " = " + std::to_string(u[k]) + " is outside the box [" +
              std::to_string(lower[k]) + ", " + std::to_string(upper[k]) + "]");
    }
    return o.alphabet;
  }
  if (o.levels.size() != m)
    bad("levels has " + std::to_string(o.levels.size()) + " entries, expected one per control (" + std::to_string(m) + ")");
  std::size_t total = 1;
  for (const std::size_t& l : o.levels) {
    if (l < 1 || l > 100000) bad("levels entry " + std::to_string(l) + ", expected 1..100000");
    total *= l;  // <= 2^20 * 100000 before the check below: cannot wrap
    if (total > (1u << 20))
      bad("the alphabet has more than 2^20 controls (levels " + std::to_string(l) + " of control " +
          std::to_string(&l - o.levels.data()) + " reach " + std::to_string(total) + ")");
  }
  std::vector<std::vector<double>> a(total, std::vector<double>(m));
  for (std::size_t i = 0; i < total; ++i) {
    std::size_t r = i;
    for (std::size_t k = m; k-- > 0;) {  // last control fastest
      const std::size_t l = o.levels[k], j = r % l;
      r /= l;
      a[i][k] = l == 1 ? 0.5 * (lower[k] + upper[k]) : lower[k] + (upper[k] - lower[k]) * double(j) / double(l - 1);
    }
  }
  return a;
}

namespace detail {

std::vector<unsigned char> build_cloud_section(const void* model, TrajectoryFn fn, const CloudLayout& L,
                                               const std::vector<std::vector<double>>& alphabet,
                                               const CloudOptions& o) {
  const std::uint32_t n = L.state_dim, m = L.control_dim;
  if (!(std::isfinite(o.horizon) && o.horizon > 0)) bad("horizon = " + std::to_string(o.horizon) + ", expected > 0");
  if (o.switches + 1 > HJT_CLOUD_MAX_SEGMENTS) bad("switches = " + std::to_string(o.switches) + ", expected 0..7");
  if (o.ras_steps > 1024) bad("ras_steps = " + std::to_string(o.ras_steps) + ", expected 0..1024");
  if (o.family.size() > HJT_CLOUD_MAX_FAMILY) bad("more than 4 family axes");
  if (!o.reference.empty() && o.reference.size() != n)
    bad("reference has " + std::to_string(o.reference.size()) + " entries, expected " + std::to_string(n));
  if (n > HJT_MAX_DIMS || m > HJT_CLOUD_MAX_CONTROLS) bad("model too large for a cloud");
  const std::size_t K = alphabet.size(), S = o.switches + 1;
  double points = 1;
  for (std::size_t s = 0; s < S; ++s) points *= double(K);
  if (points > double(1u << 26)) bad("alphabet^(switches+1) = " + std::to_string(points) + " points, at most 2^26");
  const std::size_t P = static_cast<std::size_t>(points);

  hjt_cloud_header h{};
  h.state_dim = n;
  h.control_dim = m;
  h.point_count = static_cast<std::uint32_t>(P);
  h.segment_count = static_cast<std::uint32_t>(S);
  h.alphabet_size = static_cast<std::uint32_t>(K);
  h.ras_steps = static_cast<std::uint32_t>(o.ras_steps);
  h.family_dim = static_cast<std::uint32_t>(o.family.size());
  h.flags = L.flags;
  for (int k = 0; k < 3; ++k) h.se2_axes[k] = L.se2_axes[k];
  h.horizon = o.horizon;
  for (std::uint32_t k = 0; k < n; ++k) h.reference[k] = o.reference.empty() ? 0.0 : o.reference[k];
  if (L.flags == HJT_CLOUD_SE2)
    for (int k = 0; k < 3; ++k) h.reference[L.se2_axes[k]] = 0.0;  // the step rotates and translates
  std::vector<hjt_cloud_family_axis> fam;
  std::size_t clouds = 1;
  for (const auto& a : o.family) {
    if (a.state_index >= n) bad("family axis state_index " + std::to_string(a.state_index) + " >= state size");
    for (int k = 0; k < 3; ++k)
      if (L.flags == HJT_CLOUD_SE2 && int(a.state_index) == L.se2_axes[k]) bad("a family axis cannot be a pose axis");
    if (a.n < 1 || (a.n > 1 && !(a.lo < a.hi))) bad("family axis needs n >= 1 and lo < hi");
    fam.push_back({static_cast<std::uint32_t>(a.state_index), static_cast<std::uint32_t>(a.n), a.lo, a.hi});
    clouds *= a.n;
  }
  h.cloud_count = static_cast<std::uint32_t>(clouds);
  const double bytes = double(clouds) * (double(P) * (n + 1) * 8 + double(P) * double(S) * 4 +
                                         double(K) * double(o.ras_steps) * n * 8);
  if (clouds > (1u << 20) || bytes > 4294967296.0)
    bad(std::to_string(clouds) + " clouds of " + std::to_string(P) + " points make " +
        std::to_string(bytes / 1048576.0) + " MiB, at most 2^20 clouds and 4 GiB (fewer family "
        "nodes or levels)");
  if (o.drifts.size() > HJT_MAX_SITUATIONS) bad("more drifts than a table has situations");
  for (std::size_t d = 0; d < o.drifts.size(); ++d) {
    const auto& w = o.drifts[d];
    const std::string at = "drift " + std::to_string(d);
    if (w.size() != n) bad(at + " has " + std::to_string(w.size()) + " rates, expected " + std::to_string(n));
    for (double r : w)
      if (!std::isfinite(r)) bad(at + " is not finite");
    if (L.flags == HJT_CLOUD_SE2 && w[L.se2_axes[2]] != 0.0) bad(at + " turns the heading (a current moves positions only)");
    for (const auto& a : fam)
      if (w[a.state_index] != 0.0) bad(at + " moves the family axis " + std::to_string(a.state_index));
  }
  h.drift_count = static_cast<std::uint32_t>(o.drifts.size());

  std::vector<unsigned char> out;
  put(out, &h, 1);
  put(out, fam.data(), fam.size());
  for (const auto& u : alphabet) put(out, u.data(), m);
  const std::size_t seq_words = (P * S + 1) / 2 * 2;  // padded to 8 bytes
  std::vector<double> ends(n * P), cost(P), paths(K * o.ras_steps * n);
  std::vector<std::uint32_t> seq(seq_words, 0);
  for (std::size_t c = 0; c < clouds; ++c) {
    double ref[HJT_MAX_DIMS] = {0};
    for (std::uint32_t k = 0; k < n; ++k) ref[k] = h.reference[k];
    std::size_t r = c;
    for (std::size_t k = fam.size(); k-- > 0;) {
      const std::size_t i = r % fam[k].n;
      r /= fam[k].n;
      ref[fam[k].state_index] = fam[k].n == 1 ? fam[k].lo : fam[k].lo + (fam[k].hi - fam[k].lo) * double(i) / double(fam[k].n - 1);
    }
    // Stored states: SE(2) clouds as they are (the reference pose is the origin), translation
    // clouds as offsets from the reference.
    const double offset_scale = L.flags == HJT_CLOUD_TRANSLATE ? 1.0 : 0.0;
#pragma omp parallel for schedule(static)
    for (std::size_t j = 0; j < P; ++j) {
      double controls[HJT_CLOUD_MAX_SEGMENTS * HJT_CLOUD_MAX_CONTROLS];
      std::size_t rest = j;
      for (std::size_t s = S; s-- > 0;) {  // the last segment's index fastest
        const std::size_t a = rest % K;
        rest /= K;
        seq[j * S + s] = static_cast<std::uint32_t>(a);
        for (std::uint32_t q = 0; q < m; ++q) controls[s * m + q] = alphabet[a][q];
      }
      double x[HJT_MAX_DIMS];
      fn(model, ref, controls, S, o.horizon / double(S), L.rk4_step, o, x, &cost[j]);
      for (std::uint32_t k = 0; k < n; ++k) ends[k * P + j] = x[k] - offset_scale * ref[k];
    }
    for (std::size_t a = 0; a < K && o.ras_steps > 0; ++a) {
      double x[HJT_MAX_DIMS], y[HJT_MAX_DIMS], unused;
      std::memcpy(x, ref, sizeof x);
      for (std::size_t k = 1; k <= o.ras_steps; ++k) {
        fn(model, x, alphabet[a].data(), 1, o.horizon / double(o.ras_steps), L.rk4_step, o, y, &unused);
        for (std::uint32_t q = 0; q < n; ++q) paths[(a * o.ras_steps + k - 1) * n + q] = y[q] - offset_scale * ref[q];
        std::memcpy(x, y, sizeof x);
      }
    }
    // A NaN endpoint or cost would be served by the runtime as a reachable state: refuse it here.
    for (std::size_t i = 0; i < ends.size(); ++i)
      if (!std::isfinite(ends[i]))
        non_finite("cloud " + std::to_string(c) + ": endpoint of sequence " +
                   std::to_string(i % P) + ", state " + std::to_string(i / P) + " is " +
                   std::to_string(ends[i]) + " (the model's dynamics gave a non-finite state)");
    for (std::size_t j = 0; j < P; ++j)
      if (!std::isfinite(cost[j]))
        non_finite("cloud " + std::to_string(c) + ": cost of sequence " + std::to_string(j) +
                   " is " + std::to_string(cost[j]));
    for (std::size_t i = 0; i < paths.size(); ++i)
      if (!std::isfinite(paths[i]))
        non_finite("cloud " + std::to_string(c) + ": RAS path entry " + std::to_string(i) + " is " +
                   std::to_string(paths[i]));
    put(out, ends.data(), ends.size());
    put(out, cost.data(), cost.size());
    put(out, seq.data(), seq.size());
    put(out, paths.data(), paths.size());
  }
  for (const auto& w : o.drifts) put(out, w.data(), w.size());
  return out;
}

void check_drift_is_additive(const void* model, const void* still,
                             void (*f)(const void*, const double*, const double*, double*),
                             std::size_t n, const std::vector<double>& drift,
                             const std::vector<std::vector<double>>& alphabet, const double* state,
                             std::string_view name) {
  double a[HJT_MAX_DIMS], b[HJT_MAX_DIMS];
  for (const auto& u : alphabet) {
    f(model, state, u.data(), a);
    f(still, state, u.data(), b);
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(a[k] - b[k] - drift[k]) > 1e-12 * (1.0 + std::abs(a[k])))
        throw Error(ErrorCode::kUnsupported,
                    "cloud: the current of model '" + std::string(name) + "' does not add a uniform drift to state " +
                        std::to_string(k) + "; its clouds cannot carry the current as a shift");
  }
}

void check_se2_invariant(const void* model, void (*f)(const void*, const double*, const double*, double*),
                         std::size_t n, const std::array<int, 3>& se2, const std::vector<double>& lo,
                         const std::vector<double>& hi,
                         const std::vector<std::vector<double>>& alphabet, std::string_view name) {
  const auto ix = static_cast<std::size_t>(se2[0]), iy = static_cast<std::size_t>(se2[1]),
             ip = static_cast<std::size_t>(se2[2]);
  for (int probe = 0; probe < 7; ++probe) {
    double x[HJT_MAX_DIMS], g[HJT_MAX_DIMS], a[HJT_MAX_DIMS], b[HJT_MAX_DIMS];
    for (std::size_t k = 0; k < n; ++k) {  // spread over the state box, deterministic
      const double t = 0.5 + 0.45 * std::sin(2.3 * probe + 1.1 * double(k) + 0.4);
      x[k] = lo[k] + t * (hi[k] - lo[k]);
    }
    // The motion g: rotate by theta about the origin, then translate by (tx, ty).
    const double theta = 0.7 + 1.3 * probe, tx = 0.9 * probe - 2.0, ty = 1.0 - 0.6 * probe;
    const double c = std::cos(theta), s = std::sin(theta);
    for (std::size_t k = 0; k < n; ++k) g[k] = x[k];
    g[ix] = c * x[ix] - s * x[iy] + tx;
    g[iy] = s * x[ix] + c * x[iy] + ty;
    g[ip] = x[ip] + theta;
    for (const auto& u : alphabet) {
      f(model, x, u.data(), a);
      f(model, g, u.data(), b);
      double want[HJT_MAX_DIMS];
      for (std::size_t k = 0; k < n; ++k) want[k] = a[k];
      want[ix] = c * a[ix] - s * a[iy];
      want[iy] = s * a[ix] + c * a[iy];
      for (std::size_t k = 0; k < n; ++k)
        if (!(std::abs(b[k] - want[k]) <= 1e-9 * (1.0 + std::abs(want[k]))))
          throw Error(ErrorCode::kUnsupported,
                      "cloud: model '" + std::string(name) + "' declares se2 axes (" +
                          std::to_string(se2[0]) + ", " + std::to_string(se2[1]) + ", " +
                          std::to_string(se2[2]) + ") but f is not invariant under planar motions: d/dt of state " +
                          std::to_string(k) + " is " + std::to_string(b[k]) + " after a rotation by " +
                          std::to_string(theta) + " rad, expected " + std::to_string(want[k]) +
                          " (a current or a position-dependent term breaks the rotate-and-translate of a cloud)");
    }
  }
}

}  // namespace detail

std::vector<unsigned char> make_cloud_section(std::string_view model_name, const CloudOptions& options) {
  std::vector<unsigned char> out;
  if (!visit_model_type(model_name, [&](auto model) { out = make_cloud_section(model, options); }))
    throw Error(ErrorCode::kInvalidSpec, "cloud: unknown model '" + std::string(model_name) + "'");
  return out;
}

}  // namespace hjtab::hjb
