// The [levelset] section of a spec file: model, axes, target/obstacle shapes, scheme options;
// parsed into a LevelSetSpec and solved through the compile-time model registry.
#pragma once
#include <toml++/toml.h>

#include <string>
#include <variant>
#include <vector>

#include "hjtab/hjb/levelset/custom_model.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/problem.hpp"

namespace hjtab::hjb::levelset {

using AnyModel = std::variant<Air3D, Dubins, Unicycle, Custom>;

// model = "custom": the spec's compiled [model] flown by the level-set solver (custom_model.hpp).
AnyModel make_custom_levelset_model(hjb::CompiledModel model, ControlMode mode,
                                    const CustomLevelSetOptions& options = {});

// Implicit shapes of targets and obstacles (ToolboxLS conventions: negative inside).
struct Shape {
  enum class Kind { kCylinder, kSphere, kBox };
  Kind kind = Kind::kCylinder;
  std::vector<double> center;                         // cylinder, sphere: one per axis
  double radius = 1.0;                                // cylinder, sphere
  std::vector<bool> ignore;                           // cylinder: axes left out of the distance
  std::vector<double> lo, hi;                         // box corners
  std::vector<double> evaluate(const Grid& g) const;  // one value per node
  // Nodes first .. first + count only (a slab of a decomposed solve).
  std::vector<double> evaluate(const Grid& g, std::size_t first, std::size_t count) const;
};

struct LevelSetSpec {
  AnyModel model;
  LevelSetProblem problem;
  LevelSetOptions options;
  std::string source;  // where it came from, for messages
  // The stored time to reach of nodes never reached within final_time: tables hold finite values
  // only, so not +inf (LevelSetResult::time_to_reach has +inf); -1 by default, never a real time.
  double unreached = -1.0;
};

// `section` is the [levelset] table; `source` names the file in error messages (kInvalidSpec).
// slab_nodes > 0: target and obstacles are evaluated on nodes slab_first .. + slab_nodes only.
// model = "custom" flies `custom` (the spec's [model], compiled by the caller); without it the
// section is refused.
LevelSetSpec parse_levelset_spec(const toml::table& section, const std::string& source = "spec",
                                 std::size_t slab_first = 0, std::size_t slab_nodes = 0,
                                 const hjb::CompiledModel* custom = nullptr);
// Parses a whole TOML document and reads its [levelset] section.
LevelSetSpec parse_levelset_spec_text(std::string_view toml_text,
                                      const std::string& source = "spec");
LevelSetResult run_levelset_spec(const LevelSetSpec& spec);

}  // namespace hjtab::hjb::levelset
