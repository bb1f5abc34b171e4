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
  std::vector<double> radii = {};  // per axis vertex (a tapering stem); empty: `radius` throughout
};

struct Ball {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
  SemanticClass cls = SemanticClass::kNode;
};

// A flat round blade without thickness, seen from both sides (a leaf that
// hides what is behind it).
struct Disc {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit
  double radius = 0.0;
  SemanticClass cls = SemanticClass::kLeaf;
};

struct Scene {
  std::vector<Tube> tubes;
  std::vector<Ball> balls;
  std::vector<Disc> discs;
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

// A sweet-pepper-like plant around the z axis: a vertical main stem
// tapering from 4.5 to 2.5 mm radius over 0.26 m, forking there into two
// branches; petioles on the main stem every 3.5 cm from 5 cm up, 137.5
// degrees apart, leaving the stem axis 40 degrees upward and drooping
// towards the tip, each with a leaf blade (a disc) hanging from its tip; one
// petiole on a fork branch; a fruit beside the stem touching no organ. Axes
// start on their parent's axis, as a plant graph has them.
struct PepperPlantOptions {
  int main_petioles = 6;
  int hidden_petiole = -1;  // this main-stem petiole's middle is inside a leaf (ball); -1: none
  bool fruit = true;
};
struct PepperPlant {
  Scene scene;
  std::vector<std::vector<Vec3>> stem_axes;     // main stem, then the fork branches
  std::vector<std::vector<double>> stem_radii;  // per axis vertex
  std::vector<int> stem_parent;                 // index into stem_axes, -1 for the main stem
  std::vector<double> stem_attach_s;
  std::vector<std::vector<Vec3>> petiole_axes;  // main stem's from the bottom, then the branch's
  std::vector<double> petiole_radius;
  std::vector<int> petiole_stem;                // index into stem_axes
  std::vector<double> petiole_attach_s;
  std::vector<Vec3> fruit_centres;
  std::vector<double> fruit_radii;
};
PepperPlant MakePepperPlant(const PepperPlantOptions& options = {});

// Surface points of the scene visible from `eye` in the sense of "facing it"
// (normal towards the eye) and not inside another primitive, on a grid of
// about `spacing` metres. Each point carries its primitive's class.
SemanticCloud SampleFacing(const Scene& scene, const Vec3& eye, double spacing);

// Ray cast depth (z, metres) and class labels of the scene for one camera;
// confidence 255 everywhere.
SensorFrame RenderFrame(const Scene& scene, const CameraIntrinsics& camera, const Pose& X_WC);

// The 640x480 camera of the pipeline tests: fx = fy = 570, centred.
CameraIntrinsics VgaCamera();

// Seven views of `scene` along an arc 0.4 m in front of `target`, 8 degrees
// apart, whose reported poses drift 1 mm and 0.3 degrees more with every
// frame (odometry drift, 6.7 mm at the end); the true poses beside them.
struct DriftingScan {
  SensorStream stream;
  std::vector<Pose> truth;
};
DriftingScan MakeDriftingArc(const Scene& scene, const Vec3& target);

// Errors of a real sensor and network put into a rendered frame, in the way
// a ToF camera (REFERENCE.md section 2) and a segmentation network make
// them. Same options and seed, same frame.
struct SensorErrors {
  double range_sigma = 0.0;        // m; Gaussian noise on the range along each pixel's ray
  double flying_pixel_prob = 0.0;  // chance that a silhouette pixel mixes its depth with what is behind
  double background_depth = 1.0;   // m; what is behind a silhouette where the frame has no depth
  int label_blobs = 0;             // blobs of `blob_class` painted onto pixels of `blob_on`
  int blob_radius_px = 3;
  SemanticClass blob_class = SemanticClass::kPetiole;
  SemanticClass blob_on = SemanticClass::kLeaf;
  uint64_t seed = 1;
};
// Flying pixels first (on the exact depth: a pixel of a surface next to one
// more than 3 % farther or to no depth takes a depth uniformly between the
// two, keeping its label), then the range noise, then the label blobs.
void AddSensorErrors(const CameraIntrinsics& camera, const SensorErrors& errors, SensorFrame* frame);

}  // namespace pb::pipeline::testing
