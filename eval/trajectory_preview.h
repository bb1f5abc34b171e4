// A picture of a camera path around the plant, for a person to check a
// trajectory before rendering with it: a front view (x-z, seen from the
// robot side) above a top view (x-y), on one scale and sharing the x axis;
// the plants as skeleton lines coloured by class (neighbours paler), the
// targets as crosses, the path coloured by time, camera frusta along it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/camera.h"
#include "plants/plant_model.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace pb::eval {

// PNG, written atomically. `title` heads the picture (the scene and type).
void WriteTrajectoryPreview(const std::filesystem::path& path, const std::string& title,
                            const plants::PlantModel& target, const sim::Neighbours& neighbours,
                            const std::vector<Vec3>& targets,
                            const std::vector<sim::TimedPose>& poses, const CameraIntrinsics& camera);

}  // namespace pb::eval
