#include "eval/render_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "core/file_io.h"
#include "core/rng.h"
#include "core/staged_dir.h"
#include "eval/trajectory_preview.h"
#include "plants/grapevine.h"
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

int RunRenderCommand(const std::vector<std::string>& args, const std::string& trajectory,
                     const std::string& camera, const std::string& out, bool preview) {
  const auto t0 = std::chrono::steady_clock::now();
  if (out.empty()) throw InputError("render: --out DIR is required");
  std::string file;
  std::vector<std::string> overrides;
  // The flags first, so that a key=value stated as well wins.
  if (!camera.empty()) {
    if (!Contains(sim::CameraPresetNames(), camera))
      throw InputError("--camera '" + camera + "': unknown camera preset; valid presets: " +
                       JoinNames(sim::CameraPresetNames()));
    overrides.push_back("camera.preset=" + camera);
  }
  if (!trajectory.empty()) {
    if (LooksLikeFile(trajectory)) {
      overrides.push_back("trajectory.type=file");
      overrides.push_back("trajectory.file=" + trajectory);
    } else if (Contains(sim::TrajectoryTypeNames(), trajectory)) {
      overrides.push_back("trajectory.type=" + trajectory);
    } else {
      throw InputError("--trajectory '" + trajectory + "': unknown trajectory; valid: " +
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
  const RenderConfig config = LoadConfig<RenderConfig>(file, overrides);

  StagedDir staged(out);
  const ScenePlants plants =
      GrowScenePlants(config.plant, config.rules, config.deleafing, config.scene, config.seed,
                      /*episode=*/0);
  const sim::Scene scene = sim::AssembleScene(config.scene, plants.target, plants.neighbours);
  const std::vector<Vec3> targets = sim::TrajectoryTargets(config.trajectory, plants.target);
  const std::vector<sim::TimedPose> poses = sim::MakeTrajectory(
      config.trajectory, targets, Rng::Stream(config.seed, 0, "trajectory"));
  if (poses.empty())
    throw InputError(file + ": trajectory.target = '" + config.trajectory.target +
                     "' gives nothing to scan (the plant has no pruning regions); choose another "
                     "target");
  // Frames go to disk as they are rendered: a long scan (thousands of
  // frames at a camera's rate) never sits in memory, and a line every few
  // seconds says how far it is.
  Rng sensor_rng = Rng::Stream(config.seed, 0, "sensors");
  const CameraIntrinsics intrinsics = config.sensors.camera.Intrinsics();
  sim::DatasetWriter writer(staged.path(), intrinsics, sim::CameraInfo::From(config.sensors.camera));
  auto last_line = std::chrono::steady_clock::now();
  sim::RenderFrames(scene, config.sensors, poses, sensor_rng, [&](size_t k, sim::DatasetFrame&& frame) {
    writer.Add(frame.sensors, frame.X_WC_true, frame.semantic, frame.instance);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_line >= std::chrono::seconds(5) && k + 1 < poses.size()) {
      std::printf("  %s: %zu/%zu frames rendered and written (%.0f s)\n", config.name.c_str(), k + 1,
                  poses.size(), std::chrono::duration<double>(now - t0).count());
      std::fflush(stdout);
      last_line = now;
    }
  });
  writer.Finish(plants.target, plants.neighbours);
  WriteFileAtomic(staged.path() / "config.resolved.yaml", ToYaml(config));
  if (preview)
    WriteTrajectoryPreview(staged.path() / "trajectory_preview.png",
                           config.name + ": " + config.trajectory.type + " trajectory, camera " +
                               config.sensors.camera.preset,
                           plants.target, plants.neighbours, targets, poses, intrinsics);
  staged.Publish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu frames, trajectory %s, camera %s, %zu neighbours -> %s (%.1f s)\n",
              config.name.c_str(), poses.size(), config.trajectory.type.c_str(),
              config.sensors.camera.preset.c_str(), plants.neighbours.size(), out.c_str(), seconds);
  return 0;
}

}  // namespace pb::eval
