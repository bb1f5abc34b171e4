#include "eval/arm_reach.h"

#include <algorithm>
#include <numbers>

#include "core/camera.h"
#include "core/classes.h"
#include "core/image_io.h"
#include "eval/matching.h"
#include "sim/mujoco_renderer.h"

namespace pb::eval {
namespace {

constexpr const char* kTruthReason = "reach_reason_truth:";
constexpr const char* kPredReason = "reach_reason_pred:";

// Verdict of one cut for the reasons table: its reason, or "reachable".
std::string Verdict(const sim::CutReach& r) { return r.reachable ? "reachable" : r.reason; }

Json CutsWithReach(const std::vector<agronomy::Cut>& cuts, const std::vector<sim::CutReach>& reach) {
  Json out = Json::array();
  for (size_t k = 0; k < cuts.size(); ++k) {
    Json j = agronomy::CutToJson(cuts[k]);
    j["reach"] = sim::CutReachToJson(reach[k]);
    out.push_back(j);
  }
  return out;
}

// The primitives of `scene` within `radius` of `centre` (a tube by its
// points): the picture needs the vine and its surroundings, not the rows far
// behind, which cost MuJoCo most of its time.
sim::Scene Around(const sim::Scene& scene, const Vec3& centre, double radius) {
  const Eigen::Vector3f c = centre.cast<float>();
  const float r = float(radius);
  sim::Scene out;
  for (const sim::Tube& t : scene.tubes)
    if (std::any_of(t.points.begin(), t.points.end(), [&](const Eigen::Vector4f& p) { return (p.head<3>() - c).norm() < r; }))
      out.tubes.push_back(t);
  for (const sim::Sphere& s : scene.spheres)
    if ((s.center - c).norm() < r) out.spheres.push_back(s);
  for (const sim::Mesh& m : scene.meshes)
    if (m.cls == ToId(SemanticClass::kGround) ||
        std::any_of(m.vertices.begin(), m.vertices.end(), [&](const Vec3f& v) { return (v - c).norm() < r; }))
      out.meshes.push_back(m);
  return out;
}

}  // namespace

EpisodeReach ReachCuts(const sim::Reachability& reach, const plants::PlantModel& truth,
                       const std::vector<agronomy::Cut>& pred, Rng rng) {
  EpisodeReach out;
  Rng truth_rng = rng.Fork("truth"), pred_rng = rng.Fork("proposed");
  out.truth = reach.EvaluateAll(truth.cuts, true, truth_rng);
  out.pred = reach.EvaluateAll(pred, false, pred_rng);
  return out;
}

Tally ScoreReach(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                 const EpisodeReach& reach, const EvalParams& params) {
  PB_CHECK(reach.truth.size() == truth.cuts.size() && reach.pred.size() == pred.size(),
           "one reachability result per cut");
  Tally t;
  auto& n = t.counts;
  n["arm_episodes"] = 1;
  n["reach_truth_cuts"] = double(truth.cuts.size());
  n["reach_pred_cuts"] = double(pred.size());
  for (const char* k : {"reach_truth_reachable", "reach_pred_reachable", "cut_executed"}) n[k] = 0;
  t.samples["reach_truth_index"];
  for (const sim::CutReach& r : reach.truth) {
    n["reach_truth_reachable"] += r.reachable;
    t.samples["reach_truth_index"].push_back(r.index);
    n[kTruthReason + Verdict(r)] += 1;
  }
  for (const sim::CutReach& r : reach.pred) {
    n["reach_pred_reachable"] += r.reachable;
    n[kPredReason + Verdict(r)] += 1;
  }
  // A true cut is executed by the reachable proposed cut it is matched to,
  // made where the robot planned it: inside the true organ's valid interval.
  const CutMatching m = MatchCuts(truth.cuts, pred, params.headline_gate_mm * 1e-3);
  for (const CutMatch& x : m.matches) {
    const agronomy::Cut& tc = truth.cuts[x.truth];
    if (!reach.pred[x.pred].reachable || tc.organ < 0 || tc.organ >= int(truth.organs.size())) continue;
    n["cut_executed"] += InsideValidInterval(truth.organs[tc.organ], tc, pred[x.pred].position,
                                             params.interval_tolerance_mm * 1e-3);
  }
  return t;
}

std::vector<ReasonCount> ReachReasons(const Tally& tally) {
  std::vector<ReasonCount> out;
  auto row = [&](const std::string& reason) -> ReasonCount& {
    for (ReasonCount& r : out)
      if (r.reason == reason) return r;
    out.push_back({reason});
    return out.back();
  };
  row("reachable");
  for (const auto& [key, count] : tally.counts) {
    if (key.rfind(kTruthReason, 0) == 0) row(key.substr(std::string(kTruthReason).size())).truth += int(count);
    if (key.rfind(kPredReason, 0) == 0) row(key.substr(std::string(kPredReason).size())).pred += int(count);
  }
  return out;
}

Json ReachJson(const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
               const EpisodeReach& reach) {
  Json j;
  j["schema"] = "prunebench.reach/1";
  j["truth_cuts"] = CutsWithReach(truth.cuts, reach.truth);
  j["proposed_cuts"] = CutsWithReach(pred, reach.pred);
  return j;
}

void WriteArmFigure(const std::filesystem::path& path, const sim::Scene& scene, const sim::Reachability& reach,
                    const plants::PlantModel& truth, const std::vector<agronomy::Cut>& pred,
                    const EpisodeReach& result) {
  // The pose to show: a reachable true cut, else a reachable proposed one,
  // else the arm at home in front of the first true cut.
  const sim::CutReach* shown = nullptr;
  Vec3 cut_point = Vec3::Zero();
  for (size_t k = 0; k < result.truth.size() && !shown; ++k)
    if (result.truth[k].reachable) shown = &result.truth[k], cut_point = truth.cuts[k].position;
  for (size_t k = 0; k < result.pred.size() && !shown; ++k)
    if (result.pred[k].reachable) shown = &result.pred[k], cut_point = pred[k].position;
  if (!shown && !result.truth.empty()) shown = &result.truth.front(), cut_point = truth.cuts.front().position;
  if (!shown) return;
  const sim::JointVector q = shown->reachable ? shown->q : reach.kinematics().home();
  const Vec3 base = shown->X_WB.translation();
  const double span = std::max(0.6, (base - cut_point).norm());
  sim::Scene both = Around(scene, 0.5 * (base + cut_point), 3.0 * span);
  const sim::Scene arm = sim::ArmScene(reach.kinematics(), q, shown->X_WB, ToId(SemanticClass::kInvalid));
  both.tubes.insert(both.tubes.end(), arm.tubes.begin(), arm.tubes.end());
  both.meshes.insert(both.meshes.end(), arm.meshes.begin(), arm.meshes.end());
  // From behind the robot, to one side and above, at the base and the cut,
  // aimed a little above the middle: the canes rise above the cuts.
  const Vec3 mid = 0.5 * (base + cut_point) + Vec3(0, 0, 0.15);
  const Vec3 eye = mid + span * Vec3(1.2, 2.4, 0.8);
  const CameraIntrinsics camera =
      CameraIntrinsics::FromHfov(640, 480, 65.0 * std::numbers::pi / 180.0, 0.05, 10.0 * span);
  sim::MujocoRenderer renderer(both, camera);
  WritePng(path, renderer.Render(LookAt(eye, mid)).rgb);
}

}  // namespace pb::eval
