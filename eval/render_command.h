// `prunebench render SCENE.yaml [--trajectory NAME|FILE.txt] [--camera PRESET]
//                    [key=value ...] --out DIR [--preview]`
//
// Renders a scene along a trajectory through the sensor models and writes a
// dataset (sim/dataset_io.h) to DIR, plus DIR/config.resolved.yaml (the scene
// file with every field stated) and, with --preview, DIR/trajectory_preview.png.
//
// Scene file format (scenes/vine_row.yaml): a YAML map with the blocks
//   name          the scene's name
//   seed          root seed; the plants, the sensor noise and the hand shake
//                 draw from streams derived from it, as episode 0 of an
//                 experiment with the same seed does
//   plant         species and generator parameters (as in experiments)
//   rules         pruning rules for the ground-truth cuts
//   deleafing     pepper leaf-pruning rules for the ground-truth cuts
//   scene         ground, trellis, neighbours (sim::SceneParams)
//   camera        camera preset and overrides (sim::CameraParams)
//   segmentation  segmentation output model (sim::SegmentationParams)
//   pose          reported pose model (sim::PoseNoiseParams)
//   trajectory    scan path and its target (sim::TrajectoryParams)
// Every block starts from its defaults; a file states only what differs.
// Keys are the same dotted paths as an experiment's (`camera.preset=...`,
// `trajectory.distance=...`). --camera P is `camera.preset=P`; --trajectory
// NAME is `trajectory.type=NAME`, and --trajectory FILE.txt (a path: it ends
// in .txt or contains a '/') is `trajectory.type=file trajectory.file=FILE.txt`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "eval/experiment.h"
#include "plants/plant_model.h"
#include "sim/scene.h"
#include "sim/sensor_model.h"
#include "sim/trajectory.h"

namespace pb::eval {

struct RenderConfig {
  std::string name = "scene";
  uint64_t seed = 1;
  PlantSpec plant;
  agronomy::SpurPruningParams rules;
  agronomy::DeleafingParams deleafing;
  sim::SceneParams scene;
  sim::SensorParams sensors;  // camera, segmentation and pose, at the top level
  sim::TrajectoryParams trajectory;

  template <class A>
  void Visit(A& a) {
    a("name", name, "scene name");
    a("seed", seed, "root seed of the plants, the sensor noise and the hand shake");
    a("plant", plant, "plant generator");
    a("rules", rules, "pruning rules for the ground-truth cuts");
    a("deleafing", deleafing, "pepper leaf-pruning rules for the ground-truth cuts");
    a("scene", scene, "scene assembly: ground, trellis, neighbours");
    sensors.Visit(a);
    a("trajectory", trajectory, "scan trajectory");
  }
};

// `args`: SCENE.yaml and key=value overrides; `trajectory` and `camera` are
// the flags' values, empty when not given. Returns the exit code; bad input
// throws InputError (exit 2) and leaves no output folder.
int RunRenderCommand(const std::vector<std::string>& args, const std::string& trajectory,
                     const std::string& camera, const std::string& out, bool preview);

}  // namespace pb::eval
