#include "addedmass/model/friction.hpp"

#include "addedmass/core/enum_names.hpp"
#include "addedmass/core/error.hpp"

namespace addedmass::model {

namespace {
constexpr core::EnumNames<TangentialModel, 2> kModelNames{
    "tangential", {{{TangentialModel::linear, "linear"}, {TangentialModel::mindlin, "mindlin"}}}};
}  // namespace

std::string_view tangential_model_name(TangentialModel model) { return kModelNames.name(model); }
TangentialModel parse_tangential_model(std::string_view name) { return kModelNames.parse(name); }

double mindlin_stiffness_ratio(double poisson_ratio) {
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) throw core::InvalidParameter("poisson_ratio", "must lie in [0, 0.5)");
  return 2.0 * (1.0 - poisson_ratio) / (2.0 - poisson_ratio);
}

double uniform_inertia_factor(int dimension) {
  if (dimension != 2 && dimension != 3) throw core::InvalidParameter("dimension", "must be 2 or 3");
  return dimension == 2 ? 0.5 : 0.4;
}

}  // namespace addedmass::model
