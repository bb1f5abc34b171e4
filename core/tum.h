// TUM RGB-D text files: pose lists "t tx ty tz qx qy qz qw" (camera-to-world
// X_WC, Hamilton quaternion, x y z w order) and image lists "t path". Lines
// starting with '#' and blank lines are comments. Readers are strict: a
// malformed line is an InputError "FILE:LINE: problem", since a silently
// skipped pose would shift every later frame.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace pb {

struct StampedPose {
  double t = 0.0;  // s
  Pose X_WC = Pose::Identity();
};

struct StampedPath {
  double t = 0.0;    // s
  std::string path;  // relative to the list's folder
};

// A quaternion may deviate this much from unit norm (files round to a few
// decimals); it is normalised on reading. Beyond it the line is rejected.
inline constexpr double kTumQuaternionTolerance = 0.01;

// Timestamps must increase strictly; fields must be finite numbers.
std::vector<StampedPose> ReadTumPoses(const std::filesystem::path& path);
std::vector<StampedPath> ReadTumList(const std::filesystem::path& path);

// `comment` becomes the '#' header lines. Written atomically. Timestamps to
// the microsecond; translations and quaternions in the shortest text that
// reads back to the same double.
void WriteTumPoses(const std::filesystem::path& path, const std::vector<StampedPose>& poses,
                   const std::string& comment);
void WriteTumList(const std::filesystem::path& path, const std::vector<StampedPath>& entries,
                  const std::string& comment);

}  // namespace pb
