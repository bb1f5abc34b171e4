// Synthetic inputs for the pipeline tests, made here so that the tests need
// neither sim/ nor plants/: tubes (polyline axis + radius) and balls, sampled
// from the side facing a viewpoint, or ray cast into labelled depth frames.
#pragma once

#include <vector>

#include "core/camera.h"
#include "core/classes.h"
#include "core/geometry.h"
#include "core/semantic_cloud.h"
#include "core/sensor_stream.h"

namespace pb::pipeline::testing {

struct Tube {
  std::vector<Vec3> axis;  // base to tip
  double radius = 0.0;
  SemanticClass cls = SemanticClass::kCane;
};

struct Ball {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
  SemanticClass cls = SemanticClass::kNode;
};

struct Scene {
  std::vector<Tube> tubes;
  std::vector<Ball> balls;
};

// Axis of a tube that starts at `start` going horizontally along `dir`, runs
// `straight` metres, turns up on an arc of `bend_radius`, then rises `rise`
// metres vertically; vertices about `step` apart.
std::vector<Vec3> BentAxis(const Vec3& start, const Vec3& dir, double straight,
                           double bend_radius, double rise, double step);

// Arc length along a polyline of its point closest to p.
double ArcLengthOf(const std::vector<Vec3>& axis, const Vec3& p);
// Point at arc length s along a polyline.
Vec3 PointAlong(const std::vector<Vec3>& axis, double s);

// A pruning region like the default vine's: a cordon piece along x at
// z = 0.95 (38 mm), a vertical spur on its top (11.5 mm, 5 cm), canes of the
// given diameters attached along the spur 18 mm apart, leaving it in
// different directions and rising, with a node (swelling 1.3x, bud ball)
// every ~5 cm; a wire under the cordon.
struct SpurRegion {
  Scene scene;
  std::vector<Vec3> spur_axis;
  std::vector<std::vector<Vec3>> cane_axes;  // from the spur axis, basal cane first
  std::vector<double> cane_diameters;
  std::vector<std::vector<double>> node_s;   // per cane, arc length of each node
  std::vector<std::vector<Vec3>> node_centres;
};
SpurRegion MakeSpurRegion(const std::vector<double>& cane_diameters, double cane_rise = 0.22);

// Surface points of the scene visible from `eye` in the sense of "facing it"
// (normal towards the eye) and not inside another primitive, on a grid of
// about `spacing` metres. Each point carries its primitive's class.
SemanticCloud SampleFacing(const Scene& scene, const Vec3& eye, double spacing);

// Ray cast depth (z, metres) and class labels of the scene for one camera;
// confidence 255 everywhere.
SensorFrame RenderFrame(const Scene& scene, const CameraIntrinsics& camera, const Pose& X_WC);

}  // namespace pb::pipeline::testing
