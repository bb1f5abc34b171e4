// The robot arms of the harness as MJCF written from their published
// kinematics (REFERENCE.md section 3): the Kinova Gen3 7-DoF of the
// grapevine paper from its joint table, and a UR5e from its standard DH
// parameters, each with capsule links, joint limits, masses, and the shear
// end effector on the flange. Strings only: MuJoCo itself stays in
// arm_kinematics.cc.
#pragma once

#include <string>
#include <vector>

namespace pb::sim {

// The models `arm.model` names (besides "none").
const std::vector<std::string>& ArmModelNames();

// The shear on the flange, in the flange frame (z out of the flange): a body
// box, then two jaws either side of the blade slot. The tool site sits in
// the slot where the branch is cut: its z is the approach (the direction the
// shear moves into the branch), its x the blade plane's normal (the branch
// axis), its y across the slot.
struct ShearGeometry {
  double opening = 0.020;       // m, slot width: the thickest branch it can cut
  double body_length = 0.11;    // m, from the flange to the slot's back
  double body_half_x = 0.025;   // m, half extents of the body box
  double body_half_y = 0.035;
  double jaw_length = 0.08;     // m, from the slot's back to the jaw tips
  double jaw_half_x = 0.003;    // m, half the blade thickness along the branch
  double jaw_half_y = 0.006;    // m, half a jaw's width across the slot
  double tool_depth = 0.03;     // m, the cut point's depth into the slot
  double tool_z() const { return body_length + tool_depth; }
};

// MJCF of `model` (gen3 | ur5e; InputError otherwise) with its base at the
// origin and the shear mounted: sites "flange" and "tool", shear geoms
// named "shear_body", "jaw_0", "jaw_1", link geoms "link_<k>", and the
// keyframe "home" (the IK's first start).
std::string ArmMjcf(const std::string& model, const ShearGeometry& shear);

}  // namespace pb::sim
