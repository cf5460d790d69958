// One situation of a .hjt as `hjtab query` and `hjtab trajectory` serve it: picked by index or
// by parameter values, valued by the onboard runtime or, for archival codecs, decoded here.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/policy.hpp"

namespace hjtab::cli {

struct HjtFile {
  explicit HjtFile(const std::string& path);
  std::string path;
  formats::HjtHandle handle;
  Grid grid;
  std::vector<std::string> names;               // situation parameters
  std::vector<std::vector<double>> params;      // one list per situation
  std::string set_metadata = "{}";              // the set's metadata JSON (hjtab build's spec)
  std::vector<std::string> situation_metadata;  // one JSON object per situation
  std::uint32_t count() const { return static_cast<std::uint32_t>(params.size()); }
  // "target_x=1;speed=2" (a CSV column name without commas or blanks), "situation_3" unnamed.
  std::string label(std::uint32_t k) const;
};

// The situations that --situation SPEC (an index, or name=value,... matching stored parameters)
// or --all-situations picks; a file of one situation needs neither. Throws with the choices.
std::vector<std::uint32_t> pick_situations(const HjtFile& file, const std::string& spec, bool all);

// V of one situation: hjt_value where the runtime decodes the codec (the vehicle's answer), the
// values decoded by hjtab::compress::decode otherwise (archival zfp / lossless), with the same
// out-of-domain policy (clamp, plus outside_slope times the distance to the box).
class SituationValue {
 public:
  SituationValue(const HjtFile& file, std::uint32_t situation);
  // HJT_OK, HJT_OUTSIDE (value written) or an error status.
  hjt_status operator()(std::span<const double> x, double* value) const;
  double value(std::span<const double> x) const;  // throws on an error status
  bool decoded_here() const { return !decoded_.empty(); }

 private:
  const HjtFile* file_;
  std::uint32_t situation_;
  std::vector<double> decoded_;
};

// The policy of a situation from the set's stored spec (hjb::policy_from_metadata).
hjb::Policy situation_policy(const HjtFile& file, std::uint32_t situation);

}  // namespace hjtab::cli
