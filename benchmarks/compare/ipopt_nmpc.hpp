// Online NMPC baseline for the AS-MPC benchmark: unicycle, N = 20 steps over 2 s, RK4 multiple
// shooting, solved by IPOPT and warm-started from the shifted previous solution.
#pragma once
#include <array>
#include <memory>
#include <vector>

namespace hjtab::bench {

struct NmpcSettings {
  int steps = 20;
  double horizon = 2.0;
  double vmax = 1.0, wmax = 1.0;
  std::array<double, 2> target{0.0, 0.0};
  double control_weight = 0.1, terminal_weight = 10.0;
};

class IpoptNmpc {
 public:
  explicit IpoptNmpc(const NmpcSettings& settings);
  ~IpoptNmpc();
  // Solves from state x (x, y, psi); writes the first control. Returns false if IPOPT failed.
  bool solve(const double* x, double* control, int* iterations);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hjtab::bench
