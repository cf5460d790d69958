// Memory limits of the readers: the machine's memory, estimates checked before allocating.
#include "hjtab/formats/memory_budget.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "hjtab/error.hpp"

namespace hjtab::formats {

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{1} << 34;  // unknown: assume 16 GiB
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::string format_bytes(double b) {
  static const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024.0 && u < 6) b /= 1024.0, ++u;
  char buf[48];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%.0f bytes", b);
  else
    std::snprintf(buf, sizeof buf, "%.3g %s", b, units[u]);
  return buf;
}

void check_memory(const std::string& file, const std::string& what, double bytes,
                  std::uint64_t limit) {
  if (limit == 0) limit = physical_memory_bytes();
  if (!(bytes > static_cast<double>(limit))) return;
  throw Error(ErrorCode::kUnsupported, file + ": " + what + " needs about " + format_bytes(bytes) +
                                           ", more than the memory limit of " +
                                           format_bytes(static_cast<double>(limit)) +
                                           " (--max-memory)");
}

std::uint64_t parse_bytes(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  double scale = 1.0;
  std::string suffix = end ? std::string(end) : std::string();
  if (!suffix.empty() && (suffix.back() == 'B' || suffix.back() == 'b') && suffix.size() > 1)
    suffix.pop_back();
  if (suffix == "K" || suffix == "k")
    scale = 1024.0;
  else if (suffix == "M" || suffix == "m")
    scale = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "g")
    scale = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "t")
    scale = 1024.0 * 1024 * 1024 * 1024;
  else if (!suffix.empty())
    scale = -1.0;
  const double bytes = v * scale;
  if (end == text.c_str() || scale < 0 || !std::isfinite(bytes) || bytes < 1 || bytes > 1.8e19)
    throw Error(ErrorCode::kInvalidArgument,
                what + " '" + text + "': expected a size such as 4G, 512M or 1000000 (bytes)");
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace hjtab::formats
