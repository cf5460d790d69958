// The attainable-set study by model name (the template lives in the header).
#include "hjtab/hjb/report/attainable.hpp"

#include "hjtab/hjb/models.hpp"

namespace hjtab::hjb::report {

AttainableStudy attainable_study(std::string_view model_name, const AttainableOptions& options) {
  AttainableStudy out;
  if (!visit_model_type(model_name, [&](auto model) { out = attainable_study(model, options); }))
    throw Error(ErrorCode::kInvalidArgument,
                "report: unknown model '" + std::string(model_name) + "'");
  return out;
}

AttainableStudy attainable_study(const AnyModel& model, const AttainableOptions& options) {
  return std::visit([&](const auto& m) { return attainable_study(m, options); }, model);
}

}  // namespace hjtab::hjb::report
