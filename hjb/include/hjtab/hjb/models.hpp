// All shipped models in one include, and the list of their spec names.
// A model is picked by name in the spec; the hot loops are instantiated per model type.
#pragma once
#include <array>
#include <string_view>

#include "hjtab/hjb/models/auv3dof.hpp"
#include "hjtab/hjb/models/auv_kinematic.hpp"
#include "hjtab/hjb/models/double_integrator.hpp"
#include "hjtab/hjb/models/integrator.hpp"
#include "hjtab/hjb/models/unicycle.hpp"

namespace hjtab::hjb {

inline constexpr std::array<std::string_view, 7> kModelNames{
    Integrator2::kName, Integrator3::kName, Unicycle::kName,     Dubins::kName,
    DoubleIntegrator::kName, Auv3dof::kName, AuvKinematic::kName};

bool is_model_name(std::string_view name);

// Calls fn(model_type_tag) for the model named `name`; returns false for an unknown name.
template <class Fn>
bool visit_model_type(std::string_view name, Fn&& fn) {
  if (name == Integrator2::kName) return fn(Integrator2{}), true;
  if (name == Integrator3::kName) return fn(Integrator3{}), true;
  if (name == Unicycle::kName) return fn(Unicycle{}), true;
  if (name == Dubins::kName) return fn(Dubins{}), true;
  if (name == DoubleIntegrator::kName) return fn(DoubleIntegrator{}), true;
  if (name == Auv3dof::kName) return fn(Auv3dof{}), true;
  if (name == AuvKinematic::kName) return fn(AuvKinematic{}), true;
  return false;
}

}  // namespace hjtab::hjb
