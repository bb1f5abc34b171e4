#include "eval/pipeline_command.h"

#include <algorithm>
#include <map>

#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "core/file_io.h"
#include "core/semantic_cloud.h"
#include "core/staged_dir.h"
#include "core/tum.h"
#include "pipeline/dataset_reader.h"

namespace pb::eval {
namespace {

// The estimated graph in plant.json's organ vocabulary, so the same tools
// read both; instances are listed with their sizes for debugging clustering.
Json OrgansJson(const pipeline::PipelineResult& result) {
  Json j = Json::object();
  j["schema"] = "prunebench.organs/1";
  j["crop"] = result.crop;
  j["rules"] = result.rules;
  Json organs = Json::array();
  for (const auto& o : result.graph.organs) {
    Json e = Json::object();
    e["id"] = o.id;
    e["class"] = std::string(ClassName(o.cls));
    e["parent"] = o.parent;
    e["attach_s"] = o.attach_s;
    if (o.axis.points().empty()) {
      e["position"] = Vec3ToJson(o.position);
      if (o.diameter > 0) e["diameter"] = o.diameter;  // fruits
    } else {
      Json skeleton = Json::array();
      const auto& points = o.axis.points();
      for (size_t i = 0; i < points.size(); ++i)
        skeleton.push_back({points[i].x(), points[i].y(), points[i].z(),
                            i < o.radius.size() ? o.radius[i] : 0.0});
      e["skeleton"] = skeleton;
      e["diameter"] = o.diameter;
    }
    // What the gentle-pruning rules read, where the graph knows it (the
    // Vid2Cuts graph), with plant.json's field names.
    if (o.wood_age > 0) e["wood_age"] = o.wood_age;
    if (o.dry) e["dry"] = true;
    if (o.broken) e["broken"] = true;
    if (o.basal) e["basal"] = true;
    if (!o.bud_direction.isZero(0.0)) e["bud_direction"] = Vec3ToJson(o.bud_direction);
    organs.push_back(e);
  }
  j["organs"] = organs;
  Json regions = Json::array();
  for (const auto& r : result.graph.regions)
    regions.push_back({{"id", r.id},
                       {"base_organ", r.base_organ},
                       {"canes", r.canes},
                       {"anchor", Vec3ToJson(r.anchor)}});
  j["pruning_regions"] = regions;
  Json instances = Json::array();
  for (const auto& in : result.instances)
    instances.push_back({{"id", in.id},
                         {"class", std::string(ClassName(in.cls))},
                         {"points", in.points.size()},
                         {"node_points", in.node_points.size()},
                         {"cane_id", in.cane_id}});
  j["instances"] = instances;
  return j;
}

}  // namespace

int RunPipelineCommand(const std::string& dataset, const std::vector<std::string>& overrides,
                       const std::string& out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (out.empty()) throw InputError("pipeline: --out DIR is required");
  if (dataset.empty()) throw InputError("pipeline: a dataset folder is required");
  for (const auto& o : overrides)
    if (o.find('=') == std::string::npos)
      throw InputError("pipeline: unexpected argument '" + o + "' (the dataset is '" + dataset +
                       "'; overrides take the form key=value)");
  const PipelineCommandConfig config = LoadConfig<PipelineCommandConfig>("", overrides);

  StagedDir staged(out);
  const SensorStream stream = pipeline::ReadSensorStream(dataset);
  const double read_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  const pipeline::PipelineResult result =
      pipeline::RunPipeline(stream, config.pipeline, config.rules);
  const double pipeline_s = std::chrono::duration<double>(Clock::now() - t1).count();

  Json cuts = Json::object();
  cuts["schema"] = "prunebench.cuts/1";
  cuts["cuts"] = agronomy::CutsToJson(result.cuts);
  WriteFileAtomic(staged.path() / "cuts.json", DumpJson(cuts));
  WriteSemanticPly(staged.path() / "cloud.ply", result.cloud);
  WriteFileAtomic(staged.path() / "organs.json", DumpJson(OrgansJson(result)));
  // The poses the frames were placed with, for TUM-format tools.
  std::vector<StampedPose> used;
  for (size_t k = 0; k < result.poses.size(); ++k) used.push_back({stream.frames[k].timestamp, result.poses[k]});
  WriteTumPoses(staged.path() / "poses.txt", used, "poses the pipeline used (registration " +
                                                       config.pipeline.registration.method + ")");
  // What registration made of each frame (VINUM table 4's columns).
  std::string use_csv = "frame,timestamp,use\n";
  std::map<std::string, int> use_count;
  for (size_t k = 0; k < result.frame_use.size(); ++k) {
    const std::string use(pipeline::FrameUseName(result.frame_use[k]));
    ++use_count[use];
    char line[96];
    std::snprintf(line, sizeof line, "%zu,%.6f,%s\n", k, stream.frames[k].timestamp, use.c_str());
    use_csv += line;
  }
  WriteFileAtomic(staged.path() / "frame_use.csv", use_csv);
  // Keyframe selection (Vid2Cuts), when it ran: what it saw in each frame.
  if (!result.keyframe_scores.empty()) {
    std::string csv = "frame,sector,foreground_share,trunk_px,sharpness,qualifies,keyframe\n";
    for (size_t k = 0; k < result.keyframe_scores.size(); ++k) {
      const pipeline::KeyframeScore& f = result.keyframe_scores[k];
      const bool key =
          std::find(result.keyframes.begin(), result.keyframes.end(), int(k)) != result.keyframes.end();
      char line[128];
      std::snprintf(line, sizeof line, "%zu,%d,%.4f,%d,%.2f,%d,%d\n", k, f.sector, f.foreground_share,
                    f.trunk_px, f.sharpness, int(f.qualifies), int(key));
      csv += line;
    }
    WriteFileAtomic(staged.path() / "keyframes.csv", csv);
  }
  Json timings = Json::object();
  timings["schema"] = "prunebench.timings/1";
  timings["frames"] = stream.frames.size();
  timings["read_s"] = read_s;
  timings["pipeline_s"] = pipeline_s;
  timings["stages_s"] = Json::object();
  for (const auto& [stage, s] : result.timings_s) timings["stages_s"][stage] = s;
  WriteFileAtomic(staged.path() / "timings.json", DumpJson(timings));
  WriteFileAtomic(staged.path() / "config.resolved.yaml", ToYaml(config));
  staged.Publish();
  std::string uses;
  for (const auto& [use, n] : use_count) uses += (uses.empty() ? "" : ", ") + std::to_string(n) + " " + use;
  std::printf("%zu frames (%s) -> %zu points (%s, %s rules), %zu instances, %zu cuts -> %s (read %.1f s, pipeline %.1f s)\n",
              stream.frames.size(), uses.c_str(), result.cloud.size(), result.crop.c_str(), result.rules.c_str(),
              result.instances.size(),
              result.cuts.size(), out.c_str(), read_s, pipeline_s);
  return 0;
}

}  // namespace pb::eval
