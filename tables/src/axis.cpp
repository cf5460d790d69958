// Axis coordinates and validation.
#include "hjtab/tables/axis.hpp"

#include <cmath>
#include <sstream>

#include "hjtab/error.hpp"

namespace hjtab {

std::vector<double> Axis::coordinates() const {
  std::vector<double> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = coordinate(i);
  return c;
}

void Axis::validate() const {
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::kInvalidArgument, "axis '" + name + "': " + what);
  };
  if (!std::isfinite(lo) || !std::isfinite(hi)) fail("lo and hi must be finite");
  if (!(lo < hi)) {
    std::ostringstream s;
    s << "lo = " << lo << " must be less than hi = " << hi;
    fail(s.str());
  }
  if (n < 2 || n > (std::size_t{1} << 30)) fail("n = " + std::to_string(n) + ", expected 2 .. 2^30");
  // Zero, denormal or infinite spacing (or nodes that round onto each other) makes every cell
  // index h-relative arithmetic meaningless: refuse it with the value.
  const double h = spacing();
  if (!std::isnormal(h) || lo + h == lo || hi - h == hi) {
    std::ostringstream s;
    s << "spacing (hi - lo) / " << (periodic ? "n" : "(n - 1)") << " = (" << hi << " - " << lo
      << ") / " << (periodic ? n : n - 1) << " = " << h << " is "
      << (h == 0              ? "zero"
          : std::isinf(h)     ? "infinite"
          : !std::isnormal(h) ? "denormal"
                              : "below the resolution of doubles at lo and hi")
      << ", expected a finite normal spacing that keeps neighbouring nodes distinct";
    fail(s.str());
  }
  if (name.size() > 32) fail("name longer than 32 bytes");
  if (unit.size() > 16) fail("unit '" + unit + "' longer than 16 bytes");
}

}  // namespace hjtab
