// The true secondary labels of Vid2Cuts (cut wounds, dry wood, buds;
// SecondaryFlag in core/classes.h) of each pixel of a rendered view: what a
// labeller paints in the paper's second mask, made from the plant model and
// the view's true depth and instance image.
//
// The rules, per pixel of the target plant (instance = organ id + 1):
//  - dry: every pixel of an organ with `dry`, and of a node whose parent is
//    dry (a dead cane's nodes and buds are dead too; a basal bud is drawn
//    on its cane's instance, so it takes the cane's flags anyway);
//  - bud: the pixel's 3D point (true depth, true pose) lies within the bud
//    sphere the scene draws (sim/scene.cc) plus a tolerance of
//    0.1 * its radius + 0.2 mm: for a count node the sphere at
//    position + kBudOffsetScale * radius * dir of radius
//    kBudRadiusScale * radius, on the node's instance; for a basal bud the
//    sphere at position + kBasalBudOffsetScale * radius * dir of radius
//    `radius`, on its parent cane's instance. A count node without a bud
//    direction has no bud drawn and none labelled;
//  - wound: an organ with `wound` ends in a flat cut at skeleton.back(); the
//    renderer closes the tube there with a cap of the end radius r. A pixel
//    of that organ is wound when its point lies within r plus the tolerance
//    (0.1 r + 0.2 mm) of the last skeleton point and not behind the plane
//    through it normal to the last segment (by more than the tolerance):
//    the cut face, not the bark just below it.
// Bud and wound need the pixel's depth: a pixel without one (out of the
// sensor's range) gets only the flags of its whole organ (dry). Neighbour
// plants carry instance 0 in the render and get no secondary labels, nor
// does any non-plant object. Pepper flower buds are not Vid2Cuts buds.
#pragma once

#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "plants/plant_model.h"

namespace pb::sim {

// Where one flag holds on an organ: points within sqrt(radius2) of `centre`
// and, when `axis` is not zero, with (p - centre) . axis >= min_along.
struct SecondaryRegion {
  Vec3f centre = Vec3f::Zero();
  float radius2 = 0.0f;
  Vec3f axis = Vec3f::Zero();
  float min_along = 0.0f;
  uint8_t flag = 0;
};

// The secondary labels of one plant, looked up by instance id.
struct SecondaryTruth {
  std::vector<uint8_t> whole;    // per instance id: flags of every pixel of it
  std::vector<uint32_t> first;   // per instance id: regions[first[i] .. first[i + 1])
  std::vector<SecondaryRegion> regions;
};

// The table of `target` (the plant whose organs the render labels).
SecondaryTruth MakeSecondaryTruth(const plants::PlantModel& target);

// The true secondary flags of the view X_WC (rendered with `camera`; its
// true depth and instance image) into `secondary`, 0 where none holds.
void LabelTrueSecondary(const SecondaryTruth& truth, const DepthImage& depth,
                        const InstanceImage& instance, const CameraIntrinsics& camera,
                        const Pose& X_WC, LabelImage* secondary);

}  // namespace pb::sim
