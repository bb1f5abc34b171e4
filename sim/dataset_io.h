// Datasets on disk, in the layout of DESIGN.md section 4 (TUM RGB-D
// compatible, plus labels and truth):
//
//   rgb/NNNNNN.png           8-bit RGB
//   depth/NNNNNN.png         16-bit, metres * 5000, 0 = no data
//   segmentation/NNNNNN.png  8-bit predicted class
//   confidence/NNNNNN.png    8-bit predicted class probability * 255
//   secondary/NNNNNN.png     8-bit predicted secondary labels, SecondaryFlag
//                            bits (1 wound, 2 dry, 4 bud), 0 = none
//   semantic/NNNNNN.png      8-bit true class            (eval only)
//   instance/NNNNNN.png      16-bit true organ id + 1    (eval only)
//   rgb.txt, depth.txt       TUM lists "timestamp path"
//   groundtruth.txt          TUM poses of the true X_WC  (eval only)
//   odometry.txt             TUM poses the pipeline is told
//   camera.json              intrinsics, depth scale and range, preset, depth model
//   truth/plant.json         the target plant; truth/neighbour_K.json the others
//
// Segmentation, confidence, secondary, semantic and instance images share the depth
// image's file name, so one list (depth.txt) indexes them all. The reader
// is pipeline/dataset_reader.h; it opens only what a robot would record.
#pragma once

#include <filesystem>
#include <string>

#include "core/camera.h"
#include "core/file_io.h"
#include "core/tum.h"
#include "plants/plant_model.h"
#include "sim/camera.h"
#include "sim/dataset.h"
#include "sim/scene.h"

namespace pb::sim {

// What camera.json records about the sensor besides the intrinsics.
struct CameraInfo {
  std::string preset = "ideal";
  Json depth_noise = Json{{"model", "ideal"}};  // the depth model and its parameters

  static CameraInfo From(const CameraParams& params);
};

// camera.json: {"width", "height", "fx", "fy", "cx", "cy", "depth_scale",
// "min_depth", "max_depth", "preset", "depth_noise"}.
Json CameraJson(const CameraIntrinsics& camera, const CameraInfo& info);

// Writes a dataset into `dir` (which must exist and be empty) frame by
// frame, so that a long scan need not be held in memory: Add each frame in
// order, then Finish writes the lists, poses, camera.json and truth/.
class DatasetWriter {
 public:
  DatasetWriter(const std::filesystem::path& dir, const CameraIntrinsics& camera, const CameraInfo& info);
  void Add(const SensorFrame& frame, const Pose& X_WC_true, const LabelImage& semantic,
           const InstanceImage& instance);
  void Finish(const plants::PlantModel& target, const Neighbours& neighbours);
  size_t frames() const { return rgb_list_.size(); }

 private:
  std::filesystem::path dir_;
  CameraIntrinsics camera_;
  CameraInfo info_;
  std::vector<StampedPath> rgb_list_, depth_list_;
  std::vector<StampedPose> truth_poses_, reported_poses_;
};

// Writes into DIR.partial and renames it to DIR when complete, so a reader
// never sees half a dataset. InputError if DIR exists and is not empty.
void WriteDataset(const std::filesystem::path& dir, const Dataset& dataset, const CameraInfo& info,
                  const plants::PlantModel& target, const Neighbours& neighbours);

}  // namespace pb::sim
