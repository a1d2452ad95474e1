#include "rollout/ray_caster.hpp"

#include "foresight/core/error.hpp"

namespace foresight {

double surface_reflectance(const IrRayModel* ray_model, const std::string& surface,
                           const std::string& what, const std::string& arena_source,
                           const std::string& calibration_source) {
  if (ray_model == nullptr) return 1.0;
  const auto it = ray_model->reflectance.find(surface);
  if (it == ray_model->reflectance.end()) {
    throw InputError::in_file(calibration_source, "surface '" + surface + "' of " + what + " in " +
                                                      arena_source +
                                                      " has no reflectance in ir_ray.reflectance");
  }
  return it->second;
}

}  // namespace foresight
