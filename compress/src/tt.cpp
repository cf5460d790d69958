// TT codec: TT-SVD (Eigen) whose truncation is tuned by bisection until the max node error meets
// eps. The runtime evaluates the cores at a point, interpolating each core along its axis.
#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "hjtab/compress/codec.hpp"
#include "codec_table.hpp"
#include "hjtab/error.hpp"
#include "hjtab/nan_aware.hpp"

namespace hjtab::compress {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Train {
  std::vector<std::uint32_t> rank;   // d + 1 entries
  std::vector<RowMatrix> cores;      // core k: r_k x (n_k * r_{k+1}), [a][i][b]
};

Train tt_svd(const Grid& grid, std::span<const double> v, double rel) {
  const std::size_t d = grid.ndim();
  Train tt;
  tt.rank.assign(d + 1, 1);
  double norm2 = 0.0;
  for (double x : v) norm2 += x * x;
  const double delta = rel * std::sqrt(norm2) / std::sqrt(static_cast<double>(d > 1 ? d - 1 : 1));
  std::vector<double> c(v.begin(), v.end());
  std::size_t rest = v.size();
  for (std::size_t k = 0; k + 1 < d; ++k) {
    const std::size_t n = grid.axis(k).n;
    rest /= n;
    const Eigen::Map<const RowMatrix> m(c.data(), static_cast<Eigen::Index>(tt.rank[k] * n), static_cast<Eigen::Index>(rest));
    Eigen::BDCSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& s = svd.singularValues();
    Eigen::Index r = s.size();
    double tail = 0.0;
    while (r > 1 && tail + s[r - 1] * s[r - 1] <= delta * delta) tail += s[r - 1] * s[r - 1], --r;
    r = std::min<Eigen::Index>(r, HJT_TT_MAX_RANK);
    tt.rank[k + 1] = static_cast<std::uint32_t>(r);
    const RowMatrix u = svd.matrixU().leftCols(r);  // rows (a, i), a slowest
    tt.cores.push_back(Eigen::Map<const RowMatrix>(u.data(), tt.rank[k], static_cast<Eigen::Index>(n * r)));
    const RowMatrix next = s.head(r).asDiagonal() * svd.matrixV().leftCols(r).transpose();
    c.assign(next.data(), next.data() + next.size());
  }
  tt.cores.push_back(Eigen::Map<const RowMatrix>(c.data(), tt.rank[d - 1], static_cast<Eigen::Index>(grid.axis(d - 1).n)));
  return tt;
}

double max_error(const Grid& grid, const Train& tt, std::span<const double> v) {
  RowMatrix p = RowMatrix::Ones(1, 1);
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const RowMatrix q = p * tt.cores[k];
    p = Eigen::Map<const RowMatrix>(q.data(), static_cast<Eigen::Index>(q.rows() * grid.axis(k).n), tt.rank[k + 1]);
  }
  MaxAbsError e;  // NaN when any node's error is NaN, so `<= tol` refuses it
  for (std::size_t i = 0; i < v.size(); ++i) e.add(p(static_cast<Eigen::Index>(i), 0) - v[i], i);
  return e.value();
}

}  // namespace

std::vector<unsigned char> encode_tt(const Grid& grid, std::span<const double> v, double tol, std::string& params) {
  // Bisection on the relative Frobenius truncation in log space: the largest that meets tol.
  double good = -16.0, bad = 0.0;
  Train best = tt_svd(grid, v, std::pow(10.0, good));
  if (!(max_error(grid, best, v) <= tol))
    throw Error(ErrorCode::kNumerical, "tt codec: even the untruncated train misses the tolerance");
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (good + bad);
    Train t = tt_svd(grid, v, std::pow(10.0, mid));
    if (max_error(grid, t, v) <= tol) {
      good = mid;
      best = std::move(t);
    } else {
      bad = mid;
    }
  }
  hjt_tt_header h{};
  h.ndim = static_cast<std::uint32_t>(grid.ndim());
  for (std::size_t k = 0; k <= grid.ndim(); ++k) h.rank[k] = best.rank[k];
  std::vector<unsigned char> out;
  detail::put(out, h);
  for (std::size_t k = 0; k < grid.ndim(); ++k) {  // [a][i][b] -> [i][a][b]
    const std::size_t n = grid.axis(k).n, ra = best.rank[k], rb = best.rank[k + 1];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t a = 0; a < ra; ++a)
        for (std::size_t b = 0; b < rb; ++b)
          detail::put(out, best.cores[k](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(i * rb + b)));
  }
  params = nlohmann::json{{"ranks", best.rank}, {"relative_truncation", std::pow(10.0, good)}}.dump();
  return out;
}

namespace detail {
namespace {

std::vector<unsigned char> tt_row_encode(const Grid& grid, std::span<const double> v,
                                         const EncodeOptions&, double tol, nlohmann::json& params) {
  std::string p;
  std::vector<unsigned char> payload = encode_tt(grid, v, tol, p);
  params = nlohmann::json::parse(p);
  return payload;
}

}  // namespace

const CodecRow kTtRow = {.codec = Codec::kTt, .name = "tt", .id = HJT_CODEC_TT,
                         .runtime_decodable = true, .lossless = false, .accuracy_target = false,
                         .encode = tt_row_encode, .decode = nullptr};

}  // namespace detail

}  // namespace hjtab::compress
