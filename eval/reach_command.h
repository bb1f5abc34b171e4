// `prunebench reach --truth plant.json [--pred cuts.json] [arm.* key=value ...] --out DIR`
//
// The arm's reachability of a plant's true cuts (and of proposed cuts, when
// given) in the plant's own scene (its trellis, pot and the ground, no
// neighbours; `scene.*` keys change it), written as
//   DIR/reach.json  {"schema": "prunebench.reach/1", "arm": {...}, "metrics": {...},
//                    "truth_cuts": [cut + "reach"], "proposed_cuts": [...]}
//   DIR/reach.png   a front view of the cuts coloured by verdict
// Here `arm.model` defaults to gen3; `none` is an error.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "sim/arm/reachability.h"
#include "sim/scene.h"

namespace pb::eval {

struct ReachCommandConfig {
  sim::ArmParams arm = [] {
    sim::ArmParams p;
    p.model = "gen3";
    return p;
  }();
  sim::SceneParams scene;

  template <class A>
  void Visit(A& a) {
    a("arm", arm, "robot arm");
    a("scene", scene, "scene assembly around the plant");
  }
};

// Returns the exit code; bad input throws InputError (exit 2) and leaves no
// output folder.
int RunReachCommand(const std::string& truth_path, const std::string& pred_path,
                    const std::vector<std::string>& overrides, const std::string& out);

}  // namespace pb::eval
