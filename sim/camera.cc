#include "sim/camera.h"

#include <numbers>
#include <sstream>

#include "core/error.h"

namespace pb::sim {

void CameraParams::Validate() const {
  // Per-field ranges are checked by the config reader; this is the
  // cross-field constraint, also for params built in code.
  if (!(min_depth < max_depth)) {
    std::ostringstream os;
    os << "min_depth (" << min_depth << ") must be less than max_depth (" << max_depth << ")";
    throw InputError(os.str());
  }
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    std::ostringstream os;
    os << "hfov_deg (" << hfov_deg << ") must be in (0, 180)";
    throw InputError(os.str());
  }
  if (width <= 0 || height <= 0) {
    std::ostringstream os;
    os << "width x height (" << width << " x " << height << ") must be positive";
    throw InputError(os.str());
  }
}

CameraIntrinsics CameraParams::Intrinsics() const {
  Validate();
  return CameraIntrinsics::FromHfov(width, height, hfov_deg * std::numbers::pi / 180.0,
                                    min_depth, max_depth);
}

}  // namespace pb::sim
