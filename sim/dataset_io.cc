#include "sim/dataset_io.h"

#include <cstdio>
#include <system_error>

#include "core/error.h"
#include "core/image_io.h"
#include "core/staged_dir.h"
#include "core/tum.h"

namespace pb::sim {
namespace {

std::string FrameName(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu.png", k);
  return buf;
}

void MakeDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create folder: " + ec.message());
}

template <class T>
void CheckSize(const Image<T>& image, const CameraIntrinsics& camera, const char* what, size_t k) {
  PB_CHECK(image.width == camera.width && image.height == camera.height,
           std::string(what) + " image of frame " + std::to_string(k) + " is " +
               std::to_string(image.width) + "x" + std::to_string(image.height) +
               ", the camera " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
}

}  // namespace

CameraInfo CameraInfo::From(const CameraParams& params) {
  CameraInfo info;
  info.preset = params.preset;
  info.depth_noise = ToJson(params.depth);
  return info;
}

Json CameraJson(const CameraIntrinsics& camera, const CameraInfo& info) {
  Json j = Json::object();
  j["width"] = camera.width;
  j["height"] = camera.height;
  j["fx"] = camera.fx;
  j["fy"] = camera.fy;
  j["cx"] = camera.cx;
  j["cy"] = camera.cy;
  j["depth_scale"] = kTumDepthScale;
  j["min_depth"] = camera.min_depth;
  j["max_depth"] = camera.max_depth;
  j["preset"] = info.preset;
  j["depth_noise"] = info.depth_noise;
  return j;
}

void WriteDatasetFiles(const std::filesystem::path& dir, const Dataset& dataset,
                       const CameraInfo& info, const plants::PlantModel& target,
                       const Neighbours& neighbours) {
  const auto& frames = dataset.sensors.frames;
  const CameraIntrinsics& camera = dataset.sensors.camera;
  PB_CHECK(dataset.X_WC_true.size() == frames.size() && dataset.semantic.size() == frames.size() &&
               dataset.instance.size() == frames.size(),
           "a dataset needs true poses and labels for every frame");
  for (const char* sub : {"rgb", "depth", "segmentation", "confidence", "semantic", "instance", "truth"})
    MakeDir(dir / sub);

  std::vector<StampedPath> rgb_list, depth_list;
  std::vector<StampedPose> truth_poses, reported_poses;
  for (size_t k = 0; k < frames.size(); ++k) {
    const SensorFrame& f = frames[k];
    const std::string name = FrameName(k);
    CheckSize(f.rgb, camera, "rgb", k);
    CheckSize(f.depth, camera, "depth", k);
    CheckSize(f.segmentation, camera, "segmentation", k);
    CheckSize(dataset.semantic[k], camera, "semantic", k);
    CheckSize(dataset.instance[k], camera, "instance", k);
    WritePng(dir / "rgb" / name, f.rgb);
    WritePng(dir / "depth" / name, EncodeDepth(f.depth));
    WritePng(dir / "segmentation" / name, f.segmentation);
    // A frame without a confidence image means "certain", as the pipeline
    // reads it; on disk every frame gets one.
    if (f.confidence.empty()) {
      WritePng(dir / "confidence" / name, ConfidenceImage(camera.width, camera.height, 255));
    } else {
      CheckSize(f.confidence, camera, "confidence", k);
      WritePng(dir / "confidence" / name, f.confidence);
    }
    WritePng(dir / "semantic" / name, dataset.semantic[k]);
    WritePng(dir / "instance" / name, dataset.instance[k]);
    rgb_list.push_back({f.timestamp, "rgb/" + name});
    depth_list.push_back({f.timestamp, "depth/" + name});
    truth_poses.push_back({f.timestamp, dataset.X_WC_true[k]});
    reported_poses.push_back({f.timestamp, f.X_WC});
  }
  WriteTumList(dir / "rgb.txt", rgb_list, "color images\nprunebench dataset");
  WriteTumList(dir / "depth.txt", depth_list,
               "depth maps (16-bit, metres * 5000, 0 = no data); segmentation/, confidence/,\n"
               "semantic/ and instance/ hold images of the same names\nprunebench dataset");
  WriteTumPoses(dir / "groundtruth.txt", truth_poses,
                "true camera poses X_WC (camera to world, optical frame)\nprunebench dataset");
  WriteTumPoses(dir / "odometry.txt", reported_poses,
                "reported camera poses X_WC (what the pipeline is told)\nprunebench dataset");
  WriteFileAtomic(dir / "camera.json", DumpJson(CameraJson(camera, info)));
  WriteFileAtomic(dir / "truth" / "plant.json", DumpJson(plants::PlantToJson(target)));
  for (size_t k = 0; k < neighbours.size(); ++k)
    WriteFileAtomic(dir / "truth" / ("neighbour_" + std::to_string(k + 1) + ".json"),
                    DumpJson(plants::PlantToJson(neighbours[k])));
}

void WriteDataset(const std::filesystem::path& dir, const Dataset& dataset, const CameraInfo& info,
                  const plants::PlantModel& target, const Neighbours& neighbours) {
  StagedDir staged(dir);
  WriteDatasetFiles(staged.path(), dataset, info, target, neighbours);
  staged.Publish();
}

}  // namespace pb::sim
