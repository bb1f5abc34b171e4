#include "core/camera.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace pb {

CameraIntrinsics CameraIntrinsics::FromHfov(int width, int height, double hfov_rad,
                                            double min_depth, double max_depth) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.fy = k.fx;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  k.min_depth = min_depth;
  k.max_depth = max_depth;
  return k;
}

void CameraIntrinsics::Validate(const std::string& where) const {
  auto fail = [&](const std::string& field, double value, const std::string& why) {
    std::ostringstream os;
    os << where << ": " << field << " = " << value << ": " << why;
    throw InputError(os.str());
  };
  if (width <= 0 || width > 8192) fail("width", width, "must be in [1, 8192]");
  if (height <= 0 || height > 8192) fail("height", height, "must be in [1, 8192]");
  if (!(fx > 0) || !std::isfinite(fx)) fail("fx", fx, "must be a finite, positive value");
  if (!(fy > 0) || !std::isfinite(fy)) fail("fy", fy, "must be a finite, positive value");
  if (!std::isfinite(cx)) fail("cx", cx, "must be finite");
  if (!std::isfinite(cy)) fail("cy", cy, "must be finite");
  if (!(min_depth >= 0)) fail("min_depth", min_depth, "must be >= 0");
  if (!(max_depth > min_depth)) fail("max_depth", max_depth, "must be greater than min_depth");
}

}  // namespace pb
