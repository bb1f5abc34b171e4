// `prunebench render SCENE.yaml [--trajectory NAME|FILE.txt] [--camera PRESET]
//                    [--episode N] [key=value ...] --out DIR [--preview]`
//
// Renders episode N (default 0) of a scene or experiment file along its
// trajectory through the sensor models and writes a dataset
// (sim/dataset_io.h) to DIR, plus DIR/config.resolved.yaml (the file with
// every field stated) and, with --preview, DIR/trajectory_preview.png.
//
// A scene file (scenes/vine_row.yaml) is an experiment file that states only
// the blocks of an episode (eval/episode.h): name, seed, plant, rules,
// scene, camera, segmentation, pose, renderer, trajectory. Any experiment
// file renders too, and episode N of it gives the frames `prunebench run`
// scores in its episode N: both go through MakeEpisode and RenderEpisode.
// Every block starts from its defaults; a file states only what differs.
// Keys are the same dotted paths as an experiment's (`camera.preset=...`,
// `trajectory.distance=...`). --camera P is `camera.preset=P`; --trajectory
// NAME is `trajectory.type=NAME`, and --trajectory FILE.txt (a path: it ends
// in .txt or contains a '/') is `trajectory.type=file trajectory.file=FILE.txt`.
#pragma once

#include <string>
#include <vector>

#include "eval/experiment.h"

namespace pb::eval {

struct RenderOptions {
  std::string trajectory;  // --trajectory, empty when not given
  std::string camera;      // --camera, empty when not given
  std::string out;         // --out
  bool preview = false;    // --preview
  int episode = 0;         // --episode
};

// `args`: SCENE.yaml and key=value overrides. Returns the exit code; bad
// input throws InputError (exit 2) and leaves no output folder.
int RunRenderCommand(const std::vector<std::string>& args, const RenderOptions& options);

}  // namespace pb::eval
