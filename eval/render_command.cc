#include "eval/render_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "core/file_io.h"
#include "core/staged_dir.h"
#include "eval/trajectory_preview.h"
#include "eval/episode.h"
#include "sim/camera.h"
#include "sim/dataset_io.h"
#include "sim/sensor_model.h"

namespace pb::eval {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A trajectory flag names a file when it looks like a path.
bool LooksLikeFile(const std::string& s) {
  return s.find('/') != std::string::npos ||
         (s.size() > 4 && s.compare(s.size() - 4, 4, ".txt") == 0);
}

}  // namespace

int RunRenderCommand(const std::vector<std::string>& args, const RenderOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.out.empty()) throw InputError("render: --out DIR is required");
  std::string file;
  std::vector<std::string> overrides;
  // The flags first, so that a key=value stated as well wins.
  if (!options.camera.empty()) {
    if (!Contains(sim::CameraPresetNames(), options.camera))
      throw InputError("--camera '" + options.camera + "': unknown camera preset; valid presets: " +
                       JoinNames(sim::CameraPresetNames()));
    overrides.push_back("camera.preset=" + options.camera);
  }
  if (!options.trajectory.empty()) {
    if (LooksLikeFile(options.trajectory)) {
      overrides.push_back("trajectory.type=file");
      overrides.push_back("trajectory.file=" + options.trajectory);
    } else if (Contains(sim::TrajectoryTypeNames(), options.trajectory)) {
      overrides.push_back("trajectory.type=" + options.trajectory);
    } else {
      throw InputError("--trajectory '" + options.trajectory + "': unknown trajectory; valid: " +
                       JoinNames(sim::TrajectoryTypeNames()) + ", or a TUM pose file (FILE.txt)");
    }
  }
  for (const auto& a : args) {
    if (a.find('=') != std::string::npos) {
      overrides.push_back(a);
    } else if (file.empty()) {
      file = a;
    } else {
      throw InputError("render: unexpected argument '" + a + "' (the scene is '" + file +
                       "'; overrides take the form key=value)");
    }
  }
  if (file.empty()) throw InputError("render: a scene file is required (for example scenes/vine_row.yaml)");
  const ExperimentConfig config = LoadConfig<ExperimentConfig>(file, overrides);
  if (options.episode < 0 || options.episode >= config.episodes)
    throw InputError("--episode " + std::to_string(options.episode) + ": " + file + " has episodes 0 to " +
                     std::to_string(config.episodes - 1));

  const Episode episode = MakeEpisode(config.episode, config.seed, options.episode, file);
  StagedDir staged(options.out);
  // Frames go to disk as they are rendered: a long scan (thousands of
  // frames at a camera's rate) never sits in memory, and a line every few
  // seconds says how far it is.
  const sim::CameraParams& camera = config.episode.sensors.camera;
  const CameraIntrinsics intrinsics = camera.Intrinsics();
  sim::DatasetWriter writer(staged.path(), intrinsics, sim::CameraInfo::From(camera));
  const size_t n = episode.poses.size();
  auto last_line = std::chrono::steady_clock::now();
  RenderEpisode(config.episode, episode, [&](size_t k, sim::DatasetFrame&& frame) {
    writer.Add(frame.sensors, frame.X_WC_true, frame.semantic, frame.instance);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_line >= std::chrono::seconds(5) && k + 1 < n) {
      std::printf("  %s: %zu/%zu frames rendered and written (%.0f s)\n", config.name.c_str(), k + 1, n,
                  std::chrono::duration<double>(now - t0).count());
      std::fflush(stdout);
      last_line = now;
    }
  });
  writer.Finish(episode.plants.target, episode.plants.neighbours);
  WriteFileAtomic(staged.path() / "config.resolved.yaml", ToYaml(config));
  const std::string& type = config.episode.trajectory.type;
  if (options.preview)
    WriteTrajectoryPreview(staged.path() / "trajectory_preview.png",
                           config.name + ": " + type + " trajectory, camera " + camera.preset,
                           episode.plants.target, episode.plants.neighbours, episode.targets, episode.poses,
                           intrinsics);
  staged.Publish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: episode %d, %zu frames, trajectory %s, camera %s, %zu neighbours -> %s (%.1f s)\n",
              config.name.c_str(), options.episode, n, type.c_str(), camera.preset.c_str(),
              episode.plants.neighbours.size(), options.out.c_str(), seconds);
  return 0;
}

}  // namespace pb::eval
