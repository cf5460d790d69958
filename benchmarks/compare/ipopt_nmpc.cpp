// IPOPT NMPC for the unicycle: variables (x_0..x_N, u_0..u_{N-1}), defects x_{k+1} - RK4(x_k, u_k),
// exact Jacobians by forward-mode dual numbers, limited-memory Hessian, warm start by shifting.
#include "ipopt_nmpc.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <cmath>

namespace hjtab::bench {
namespace {

constexpr int kNx = 3, kNu = 2, kNd = kNx + kNu;

// A dual number with derivatives w.r.t. (x, u) of one stage.
struct Dual {
  double v = 0;
  double d[kNd] = {0, 0, 0, 0, 0};
};
Dual operator+(const Dual& a, const Dual& b) {
  Dual r;
  r.v = a.v + b.v;
  for (int i = 0; i < kNd; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
Dual operator*(double s, const Dual& a) {
  Dual r;
  r.v = s * a.v;
  for (int i = 0; i < kNd; ++i) r.d[i] = s * a.d[i];
  return r;
}
Dual operator*(const Dual& a, const Dual& b) {
  Dual r;
  r.v = a.v * b.v;
  for (int i = 0; i < kNd; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
Dual dcos(const Dual& a) {
  Dual r;
  r.v = std::cos(a.v);
  for (int i = 0; i < kNd; ++i) r.d[i] = -std::sin(a.v) * a.d[i];
  return r;
}
Dual dsin(const Dual& a) {
  Dual r;
  r.v = std::sin(a.v);
  for (int i = 0; i < kNd; ++i) r.d[i] = std::cos(a.v) * a.d[i];
  return r;
}

void f(const Dual* x, const Dual* u, Dual* dx) {
  dx[0] = u[0] * dcos(x[2]);
  dx[1] = u[0] * dsin(x[2]);
  dx[2] = u[1];
}

// One RK4 step of length h from (x, u); out[i].d holds d out_i / d(x, u).
void rk4(const double* x0, const double* u0, double h, Dual* out) {
  Dual x[kNx], u[kNu], k1[kNx], k2[kNx], k3[kNx], k4[kNx], t[kNx];
  for (int i = 0; i < kNx; ++i) x[i].v = x0[i], x[i].d[i] = 1;
  for (int i = 0; i < kNu; ++i) u[i].v = u0[i], u[i].d[kNx + i] = 1;
  f(x, u, k1);
  for (int i = 0; i < kNx; ++i) t[i] = x[i] + (0.5 * h) * k1[i];
  f(t, u, k2);
  for (int i = 0; i < kNx; ++i) t[i] = x[i] + (0.5 * h) * k2[i];
  f(t, u, k3);
  for (int i = 0; i < kNx; ++i) t[i] = x[i] + h * k3[i];
  f(t, u, k4);
  for (int i = 0; i < kNx; ++i) out[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

using Ipopt::Index;
using Ipopt::Number;

class UnicycleNlp : public Ipopt::TNLP {
 public:
  UnicycleNlp(const NmpcSettings& s) : s_(s), n_(s.steps), h_(s.horizon / s.steps) {
    guess_.assign((n_ + 1) * kNx + n_ * kNu, 0.0);
    mult_.assign((n_ + 1) * kNx, 0.0);
  }
  double x0[kNx] = {0, 0, 0};
  std::vector<double> guess_, mult_, zl_, zu_;
  bool warm_ = false;
  double first_u[kNu] = {0, 0};

  int xi(int k) const { return k * kNx; }
  int ui(int k) const { return (n_ + 1) * kNx + k * kNu; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(guess_.size());
    m = (n_ + 1) * kNx;
    nnz_jac = kNx + n_ * kNx * (1 + kNd);  // x_0 = given; x_{k+1} - RK4(x_k, u_k)
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -1e19, xu[i] = 1e19;
    for (int k = 0; k < n_; ++k) {
      xl[ui(k)] = 0.0, xu[ui(k)] = s_.vmax;
      xl[ui(k) + 1] = -s_.wmax, xu[ui(k) + 1] = s_.wmax;
    }
    for (Index i = 0; i < m; ++i) gl[i] = gu[i] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = guess_[i];
    if (init_z)
      for (Index i = 0; i < n; ++i) z_L[i] = zl_.empty() ? 1.0 : zl_[i], z_U[i] = zu_.empty() ? 1.0 : zu_[i];
    if (init_lambda)
      for (Index i = 0; i < m; ++i) lambda[i] = mult_[i];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = 0;
    for (int k = 0; k < n_; ++k) {
      const double* p = x + xi(k);
      const double* u = x + ui(k);
      obj += h_ * ((p[0] - s_.target[0]) * (p[0] - s_.target[0]) + (p[1] - s_.target[1]) * (p[1] - s_.target[1]) +
                   s_.control_weight * (u[0] * u[0] + u[1] * u[1]));
    }
    const double* p = x + xi(n_);
    obj += s_.terminal_weight * ((p[0] - s_.target[0]) * (p[0] - s_.target[0]) + (p[1] - s_.target[1]) * (p[1] - s_.target[1]));
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0;
    for (int k = 0; k <= n_; ++k) {
      const double w = k < n_ ? h_ : s_.terminal_weight;
      g[xi(k)] = 2 * w * (x[xi(k)] - s_.target[0]);
      g[xi(k) + 1] = 2 * w * (x[xi(k) + 1] - s_.target[1]);
    }
    for (int k = 0; k < n_; ++k)
      for (int j = 0; j < kNu; ++j) g[ui(k) + j] = 2 * h_ * s_.control_weight * x[ui(k) + j];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (int i = 0; i < kNx; ++i) g[i] = x[i] - x0[i];
    for (int k = 0; k < n_; ++k) {
      Dual y[kNx];
      rk4(x + xi(k), x + ui(k), h_, y);
      for (int i = 0; i < kNx; ++i) g[xi(k + 1) + i] = x[xi(k + 1) + i] - y[i].v;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col, Number* val) override {
    Index e = 0;
    if (!val) {
      for (int i = 0; i < kNx; ++i) row[e] = i, col[e] = i, ++e;
      for (int k = 0; k < n_; ++k)
        for (int i = 0; i < kNx; ++i) {
          row[e] = xi(k + 1) + i, col[e] = xi(k + 1) + i, ++e;
          for (int j = 0; j < kNd; ++j) row[e] = xi(k + 1) + i, col[e] = j < kNx ? xi(k) + j : ui(k) + j - kNx, ++e;
        }
      return true;
    }
    for (int i = 0; i < kNx; ++i) val[e++] = 1.0;
    for (int k = 0; k < n_; ++k) {
      Dual y[kNx];
      rk4(x + xi(k), x + ui(k), h_, y);
      for (int i = 0; i < kNx; ++i) {
        val[e++] = 1.0;
        for (int j = 0; j < kNd; ++j) val[e++] = -y[i].d[j];
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L, const Number* z_U,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    first_u[0] = x[ui(0)], first_u[1] = x[ui(0) + 1];
    // Warm start for the next call: shift states and controls one stage (receding horizon).
    for (int k = 0; k < n_; ++k)
      for (int i = 0; i < kNx; ++i) guess_[xi(k) + i] = x[xi(k + 1) + i];
    for (int i = 0; i < kNx; ++i) guess_[xi(n_) + i] = x[xi(n_) + i];
    for (int k = 0; k + 1 < n_; ++k)
      for (int j = 0; j < kNu; ++j) guess_[ui(k) + j] = x[ui(k + 1) + j];
    zl_.assign(z_L, z_L + n);
    zu_.assign(z_U, z_U + n);
    mult_.assign(lambda, lambda + m);
    warm_ = true;
  }

  NmpcSettings s_;
  int n_;
  double h_;
};

}  // namespace

struct IpoptNmpc::Impl {
  Ipopt::SmartPtr<UnicycleNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

IpoptNmpc::IpoptNmpc(const NmpcSettings& s) : impl_(new Impl) {
  impl_->nlp = new UnicycleNlp(s);
  impl_->app = IpoptApplicationFactory();
  auto& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("hessian_approximation", "limited-memory");
  o.SetNumericValue("tol", 1e-6);
  o.SetIntegerValue("max_iter", 200);
  o.SetStringValue("linear_solver", "mumps");
  impl_->app->Initialize();
}

IpoptNmpc::~IpoptNmpc() = default;

bool IpoptNmpc::solve(const double* x, double* control, int* iterations) {
  UnicycleNlp& nlp = *impl_->nlp;
  for (int i = 0; i < kNx; ++i) nlp.x0[i] = x[i];
  if (!nlp.warm_)
    for (int k = 0; k <= nlp.n_; ++k)
      for (int i = 0; i < kNx; ++i) nlp.guess_[nlp.xi(k) + i] = x[i];
  for (int i = 0; i < kNx; ++i) nlp.guess_[i] = x[i];
  auto& o = *impl_->app->Options();
  if (nlp.warm_) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-6);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    o.SetNumericValue("mu_init", 1e-4);
  }
  const Ipopt::ApplicationReturnStatus st = impl_->app->OptimizeTNLP(impl_->nlp);
  control[0] = nlp.first_u[0];
  control[1] = nlp.first_u[1];
  if (iterations) *iterations = Ipopt::IsValid(impl_->app->Statistics()) ? impl_->app->Statistics()->IterationCount() : -1;
  return st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
}

}  // namespace hjtab::bench
