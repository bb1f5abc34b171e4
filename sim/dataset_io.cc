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

DatasetWriter::DatasetWriter(const std::filesystem::path& dir, const CameraIntrinsics& camera,
                             const CameraInfo& info)
    : dir_(dir), camera_(camera), info_(info) {
  for (const char* sub :
       {"rgb", "depth", "segmentation", "confidence", "secondary", "semantic", "instance", "truth"})
    MakeDir(dir_ / sub);
}

void DatasetWriter::Add(const SensorFrame& f, const Pose& X_WC_true, const LabelImage& semantic,
                        const InstanceImage& instance) {
  const size_t k = frames();
  const std::string name = FrameName(k);
  CheckSize(f.rgb, camera_, "rgb", k);
  CheckSize(f.depth, camera_, "depth", k);
  CheckSize(f.segmentation, camera_, "segmentation", k);
  CheckSize(semantic, camera_, "semantic", k);
  CheckSize(instance, camera_, "instance", k);
  WritePng(dir_ / "rgb" / name, f.rgb);
  WritePng(dir_ / "depth" / name, EncodeDepth(f.depth));
  WritePng(dir_ / "segmentation" / name, f.segmentation);
  // A frame without a confidence image means "certain", as the pipeline
  // reads it; on disk every frame gets one.
  if (f.confidence.empty()) {
    WritePng(dir_ / "confidence" / name, ConfidenceImage(camera_.width, camera_.height, 255));
  } else {
    CheckSize(f.confidence, camera_, "confidence", k);
    WritePng(dir_ / "confidence" / name, f.confidence);
  }
  // Likewise a frame without a secondary image means "none predicted".
  if (f.secondary.empty()) {
    WritePng(dir_ / "secondary" / name, LabelImage(camera_.width, camera_.height, 0));
  } else {
    CheckSize(f.secondary, camera_, "secondary", k);
    WritePng(dir_ / "secondary" / name, f.secondary);
  }
  WritePng(dir_ / "semantic" / name, semantic);
  WritePng(dir_ / "instance" / name, instance);
  rgb_list_.push_back({f.timestamp, "rgb/" + name});
  depth_list_.push_back({f.timestamp, "depth/" + name});
  truth_poses_.push_back({f.timestamp, X_WC_true});
  reported_poses_.push_back({f.timestamp, f.X_WC});
}

void DatasetWriter::Finish(const plants::PlantModel& target, const Neighbours& neighbours) {
  WriteTumList(dir_ / "rgb.txt", rgb_list_, "color images\nprunebench dataset");
  WriteTumList(dir_ / "depth.txt", depth_list_,
               "depth maps (16-bit, metres * 5000, 0 = no data); segmentation/, confidence/,\n"
               "secondary/, semantic/ and instance/ hold images of the same names\nprunebench dataset");
  WriteTumPoses(dir_ / "groundtruth.txt", truth_poses_,
                "true camera poses X_WC (camera to world, optical frame)\nprunebench dataset");
  WriteTumPoses(dir_ / "odometry.txt", reported_poses_,
                "reported camera poses X_WC (what the pipeline is told)\nprunebench dataset");
  WriteFileAtomic(dir_ / "camera.json", DumpJson(CameraJson(camera_, info_)));
  WriteFileAtomic(dir_ / "truth" / "plant.json", DumpJson(plants::PlantToJson(target)));
  for (size_t k = 0; k < neighbours.size(); ++k)
    WriteFileAtomic(dir_ / "truth" / ("neighbour_" + std::to_string(k + 1) + ".json"),
                    DumpJson(plants::PlantToJson(neighbours[k])));
}

void WriteDataset(const std::filesystem::path& dir, const Dataset& dataset, const CameraInfo& info,
                  const plants::PlantModel& target, const Neighbours& neighbours) {
  const auto& frames = dataset.sensors.frames;
  PB_CHECK(dataset.X_WC_true.size() == frames.size() && dataset.semantic.size() == frames.size() &&
               dataset.instance.size() == frames.size(),
           "a dataset needs true poses and labels for every frame");
  StagedDir staged(dir);
  DatasetWriter writer(staged.path(), dataset.sensors.camera, info);
  for (size_t k = 0; k < frames.size(); ++k)
    writer.Add(frames[k], dataset.X_WC_true[k], dataset.semantic[k], dataset.instance[k]);
  writer.Finish(target, neighbours);
  staged.Publish();
}

}  // namespace pb::sim
