// Reads a dataset folder (DESIGN.md section 4) into the pipeline's input. It
// opens only what a robot records: camera.json, depth.txt with the depth,
// segmentation, confidence and secondary images, rgb.txt with the colour
// images, and odometry.txt. Ground truth in the same folder (groundtruth.txt, semantic/,
// instance/, truth/) is never read, so the pipeline runs unchanged on a
// dataset recorded by a real camera in the same layout.
//
// Frames are those of depth.txt, in order. Colour images and poses are
// matched to each depth frame by the nearest timestamp within
// kAssociationTolerance_s (the TUM benchmark's associate.py default), so
// real recordings whose streams are not stamped identically still read.
// Segmentation, confidence and secondary images carry the depth image's file
// name; without a confidence/ folder every label counts as certain, without
// a secondary/ folder (older datasets, networks without Vid2Cuts' second
// mask) SensorFrame::secondary stays empty. A secondary pixel with a bit
// beyond the SecondaryFlag bits (1, 2, 4) is an InputError.
//
// Every problem is an InputError naming the file and what is wrong: a
// missing or corrupt PNG, an image whose size differs from camera.json, a
// field missing from camera.json, a malformed list or pose file,
// non-monotonic timestamps, a depth frame without an image or pose.
#pragma once

#include <filesystem>

#include "core/camera.h"
#include "core/sensor_stream.h"

namespace pb::pipeline {

inline constexpr double kAssociationTolerance_s = 0.02;

// camera.json: the intrinsics and (through depth_scale) the depth units.
CameraIntrinsics ReadCameraJson(const std::filesystem::path& file, double* depth_scale);

SensorStream ReadSensorStream(const std::filesystem::path& dir);

}  // namespace pb::pipeline
