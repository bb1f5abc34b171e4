// Segmentation output model: per-class IoU of each preset on rendered scans,
// consistency across views, confidence, and bad input.
#include "sim/segmentation_noise.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "core/classes.h"
#include "core/config.h"
#include "plants/grapevine.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/secondary_labels.h"
#include "sim/sensor_model.h"
#include "sim_test_util.h"

namespace pb::sim {
namespace {

using testing::MakeTube;

CameraIntrinsics Camera() {
  return CameraIntrinsics::FromHfov(640, 480, 69.0 * std::numbers::pi / 180.0, 0.05, 5.0);
}

// A grown vine with its trellis wire and ground, plus two stubs of arm wood
// on the cordon (the generator grows spurs straight from the cordon).
Scene VineScene() {
  const plants::PlantModel plant =
      plants::GrowGrapevine(plants::GrapevineParams{}, agronomy::PruningRules{}, 3);
  Scene scene = AssembleScene(SceneParams{}, plant);
  int arms = 0;
  for (const plants::Organ& o : plant.organs) {
    if (o.cls != SemanticClass::kCordon || o.skeleton.size() < 4 || arms >= 2) continue;
    const Eigen::Vector4d& q = o.skeleton[o.skeleton.size() / 2];
    const Vec3 p = q.head<3>();
    scene.tubes.push_back(MakeTube({p, p + Vec3(0.01, 0.02, 0.06), p + Vec3(0.02, 0.03, 0.11)},
                                   0.012f, SemanticClass::kArm, uint16_t(60000 + arms)));
    ++arms;
  }
  return scene;
}

// 20 views from the robot side, along the row, trunk to canes.
std::vector<Pose> VineViews() {
  std::vector<Pose> views;
  for (int i = 0; i < 20; ++i) {
    const double x = -0.4 + 0.8 * i / 19.0;
    const Vec3 eye(x, 1.1, 0.9 + 0.2 * std::sin(1.3 * i));
    const Vec3 target(0.7 * x, 0.0, 0.85 + 0.25 * std::cos(0.7 * i));
    views.push_back(LookAt(eye, target));
  }
  return views;
}

// A potted sweet pepper: main and side stems, petioles with leaf blades in a
// 137.5 deg phyllotaxis, and fruit, on the ground.
Scene PepperScene() {
  Scene s;
  Mesh ground;
  ground.vertices = {Vec3f(-3, -3, 0), Vec3f(3, -3, 0), Vec3f(3, 3, 0), Vec3f(-3, 3, 0)};
  ground.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  ground.cls = ToId(SemanticClass::kGround);
  s.meshes.push_back(ground);
  s.tubes.push_back(MakeTube({{0, 0, 0}, {0, 0, 0.45}, {0.01, 0, 0.7}}, 0.006f, SemanticClass::kStem, 1));
  s.tubes.push_back(MakeTube({{0, 0, 0.45}, {0.15, 0.05, 0.75}}, 0.004f, SemanticClass::kStem, 2));
  s.tubes.push_back(MakeTube({{0, 0, 0.45}, {-0.14, -0.03, 0.72}}, 0.004f, SemanticClass::kStem, 3));
  uint16_t id = 10;
  for (int j = 0; j < 9; ++j) {
    const double phi = j * 137.5 * std::numbers::pi / 180.0, h = 0.1 + 0.065 * j;
    const Vec3 dir(std::cos(phi), std::sin(phi), 0.0);
    const Vec3 base(0, 0, h), tip = base + 0.06 * dir + Vec3(0, 0, 0.02);
    s.tubes.push_back(MakeTube({base, tip}, 0.0025f, SemanticClass::kPetiole, id++));
    // Leaf blade: an ellipse 13 x 6 cm from the petiole tip, drooping 20 deg.
    const Vec3 along = (dir + Vec3(0, 0, -0.36)).normalized();
    const Vec3 side = Vec3::UnitZ().cross(dir).normalized();
    Mesh leaf;
    leaf.vertices.push_back((tip + 0.065 * along).cast<float>());
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * std::numbers::pi * k / 16;
      leaf.vertices.push_back((tip + 0.065 * along + 0.065 * std::cos(a) * along +
                               0.03 * std::sin(a) * side)
                                  .cast<float>());
      leaf.triangles.emplace_back(0, 1 + k, 1 + (k + 1) % 16);
    }
    leaf.cls = ToId(SemanticClass::kLeaf);
    leaf.instance = id++;
    s.meshes.push_back(leaf);
  }
  for (int j = 0; j < 3; ++j) {
    const double phi = 0.8 + j * 2.1;
    s.spheres.push_back(Sphere{Vec3f(0.07f * float(std::cos(phi)), 0.07f * float(std::sin(phi)),
                                     float(0.3 + 0.1 * j)),
                               0.04f, ToId(SemanticClass::kFruit), id++});
  }
  return s;
}

std::vector<Pose> PepperViews() {
  std::vector<Pose> views;
  for (int i = 0; i < 20; ++i) {
    const double a = -1.0 + 2.0 * i / 19.0 + std::numbers::pi / 2;
    const Vec3 eye(0.6 * std::cos(a), 0.6 * std::sin(a), 0.25 + 0.3 * (i % 4) / 3.0);
    views.push_back(LookAt(eye, Vec3(0, 0, 0.4)));
  }
  return views;
}

struct Counts {
  double tp = 0, fp = 0, fn = 0, truth = 0;
  double IoU() const { return tp / (tp + fp + fn); }
};

// Per-class IoU of a preset accumulated over the views.
std::map<std::string, Counts> MeasureIoU(const Scene& scene, const std::vector<Pose>& views,
                                         const SegmentationParams& params, uint64_t seed) {
  const CameraIntrinsics k = Camera();
  const EmbreeRenderer renderer(scene);
  SegmentationErrorModel model(params, seed);
  Rng rng(seed + 1);
  std::map<std::string, Counts> out;
  LabelImage seg;
  ConfidenceImage conf;
  for (const Pose& X_WC : views) {
    const RenderedFrame frame = renderer.Render(X_WC, k);
    model.Apply(frame, k, X_WC, rng, &seg, &conf);
    for (const std::string& name : params.classes) {
      const uint8_t c = ToId(*ClassFromName(name));
      Counts& n = out[name];
      for (size_t i = 0; i < seg.data.size(); ++i) {
        const bool t = frame.semantic.data[i] == c, p = seg.data[i] == c;
        n.tp += t && p;
        n.fp += !t && p;
        n.fn += t && !p;
        n.truth += t;
      }
    }
  }
  return out;
}

void ExpectIoU(const std::map<std::string, Counts>& measured,
               const std::map<std::string, double>& target, const std::string& preset) {
  for (const auto& [name, want] : target) {
    SCOPED_TRACE(preset + " " + name);
    const Counts& c = measured.at(name);
    ASSERT_GT(c.truth, 2000) << "the scene must show the class";
    std::printf("[calib] %s %-8s IoU %.3f target %.3f (%.0f true px over 20 frames)\n",
                preset.c_str(), name.c_str(), c.IoU(), want, c.truth);
    EXPECT_NEAR(c.IoU(), want, 0.05);
  }
}

// The IoU a preset promises: recall / (1 + FP ratio).
std::map<std::string, double> PresetTargets(const SegmentationParams& p,
                                            const std::vector<std::string>& only) {
  std::map<std::string, double> t;
  for (size_t i = 0; i < p.classes.size(); ++i)
    if (std::find(only.begin(), only.end(), p.classes[i]) != only.end())
      t[p.classes[i]] = p.recall[i] / (1 + p.false_positive_ratio[i]);
  return t;
}

TEST(SegmentationPresets, Vid2CutsDdrnetMeetsThePaperIoUs) {
  // Vid2Cuts table 2 (DDRNet) on our classes: one-year = cane, two-year =
  // spur / arm / cordon, stem = trunk.
  const std::map<std::string, double> paper = {{"cane", 0.48},  {"spur", 0.45}, {"arm", 0.45},
                                               {"cordon", 0.45}, {"trunk", 0.61}, {"node", 0.23},
                                               {"wire", 0.39}};
  const SegmentationParams p = SegmentationParams::FromPreset("vid2cuts_ddrnet");
  ExpectIoU(MeasureIoU(VineScene(), VineViews(), p, 17), paper, "vid2cuts_ddrnet");
}

TEST(SegmentationPresets, PepperPaperMeetsItsMeanIoU) {
  const SegmentationParams p = SegmentationParams::FromPreset("pepper_paper");
  const auto targets = PresetTargets(p, {"stem", "petiole", "leaf", "fruit"});
  ASSERT_EQ(targets.size(), 4u);
  double mean = 0;
  for (const auto& [name, t] : targets) mean += t / 4;
  EXPECT_NEAR(mean, 0.7486, 0.01);  // the paper's best IoU, 74.86 %
  const auto measured = MeasureIoU(PepperScene(), PepperViews(), p, 23);
  ExpectIoU(measured, targets, "pepper_paper");
  double measured_mean = 0;
  for (const auto& [name, t] : targets) measured_mean += measured.at(name).IoU() / 4;
  std::printf("[calib] pepper_paper mIoU %.3f\n", measured_mean);
  EXPECT_NEAR(measured_mean, 0.75, 0.03);
}

TEST(SegmentationPresets, ModerateMeetsItsTargetsOnBothSpecies) {
  const SegmentationParams p = SegmentationParams::FromPreset("moderate");
  ExpectIoU(MeasureIoU(VineScene(), VineViews(), p, 29),
            PresetTargets(p, {"trunk", "cordon", "arm", "spur", "cane", "node", "wire"}),
            "moderate(vine)");
  ExpectIoU(MeasureIoU(PepperScene(), PepperViews(), p, 31),
            PresetTargets(p, {"stem", "petiole", "leaf", "fruit"}), "moderate(pepper)");
}

TEST(SegmentationPresets, PerfectIsTheTruthAtFullConfidence) {
  const CameraIntrinsics k = Camera();
  const Pose X_WC = VineViews()[5];
  const RenderedFrame frame = EmbreeRenderer(VineScene()).Render(X_WC, k);
  EXPECT_EQ(ToJson(SegmentationParams{}), ToJson(SegmentationParams::FromPreset("perfect")));
  EXPECT_EQ(SegmentationParams{}.classes.size(), size_t(kNumClasses - 1));  // every class but background
  SegmentationErrorModel model(SegmentationParams{}, 1);
  Rng rng(1);
  LabelImage seg;
  ConfidenceImage conf;
  model.Apply(frame, k, X_WC, rng, &seg, &conf);
  EXPECT_EQ(seg.data, frame.semantic.data);
  for (uint8_t c : conf.data) ASSERT_EQ(c, 255);
}

TEST(SegmentationPresets, ClassesAPresetDoesNotKnowArePredictedBackground) {
  const CameraIntrinsics k = Camera();
  const Pose X_WC = VineViews()[5];
  const RenderedFrame frame = EmbreeRenderer(VineScene()).Render(X_WC, k);
  SegmentationErrorModel model(SegmentationParams::FromPreset("pepper_paper"), 1);
  Rng rng(1);
  LabelImage seg;
  ConfidenceImage conf;
  model.Apply(frame, k, X_WC, rng, &seg, &conf);
  for (uint8_t c : seg.data) ASSERT_EQ(c, ToId(SemanticClass::kBackground));
}

// Share of each organ's pixels predicted wrongly, for organs seen well.
std::map<uint16_t, double> OrganErrors(const RenderedFrame& f, const LabelImage& seg) {
  std::map<uint16_t, std::pair<double, double>> n;
  for (size_t i = 0; i < seg.data.size(); ++i) {
    const uint16_t id = f.instance.data[i];
    if (id == 0) continue;
    n[id].first += seg.data[i] != f.semantic.data[i];
    n[id].second += 1;
  }
  std::map<uint16_t, double> e;
  for (const auto& [id, c] : n)
    if (c.second >= 40) e[id] = c.first / c.second;
  return e;
}

TEST(SegmentationErrors, StayWithTheSameOrgansAcrossNearbyViews) {
  const CameraIntrinsics k = Camera();
  const EmbreeRenderer renderer(VineScene());
  const Pose a = LookAt(Vec3(0.0, 1.0, 1.0), Vec3(0.0, 0.0, 0.95));
  const Pose b = LookAt(Vec3(0.04, 0.98, 1.02), Vec3(0.01, 0.0, 0.95));
  const RenderedFrame fa = renderer.Render(a, k), fb = renderer.Render(b, k);
  const SegmentationParams p = SegmentationParams::FromPreset("vid2cuts_ddrnet");
  LabelImage sa, sb, sc;
  ConfidenceImage conf;
  SegmentationErrorModel model(p, 77), other(p, 78);
  Rng rng(5);
  model.Apply(fa, k, a, rng, &sa, &conf);
  model.Apply(fb, k, b, rng, &sb, &conf);
  other.Apply(fb, k, b, rng, &sc, &conf);
  const auto ea = OrganErrors(fa, sa), eb = OrganErrors(fb, sb), ec = OrganErrors(fb, sc);
  double same = 0, reseeded = 0;
  int organs = 0;
  for (const auto& [id, e] : ea) {
    if (!eb.count(id) || !ec.count(id)) continue;
    same += std::abs(e - eb.at(id));
    reseeded += std::abs(e - ec.at(id));
    ++organs;
  }
  same /= organs;
  reseeded /= organs;
  std::printf("[calib] per-organ error share differs by %.3f between nearby views, %.3f with "
              "another seed (%d organs)\n",
              same, reseeded, organs);
  ASSERT_GT(organs, 20);
  EXPECT_LT(same, 0.6 * reseeded);
}

TEST(SegmentationConfidence, HighWhereRightLowerAtBoundariesAndOnErrors) {
  const CameraIntrinsics k = Camera();
  const Pose X_WC = VineViews()[8];
  const RenderedFrame frame = EmbreeRenderer(VineScene()).Render(X_WC, k);
  SegmentationErrorModel model(SegmentationParams::FromPreset("vid2cuts_ddrnet"), 3);
  Rng rng(4);
  LabelImage seg;
  ConfidenceImage conf;
  model.Apply(frame, k, X_WC, rng, &seg, &conf);
  double right_inside = 0, right_edge = 0, wrong = 0;
  double n_inside = 0, n_edge = 0, n_wrong = 0;
  for (int v = 1; v + 1 < k.height; ++v) {
    for (int u = 1; u + 1 < k.width; ++u) {
      const size_t i = size_t(v) * k.width + u;
      const double c = conf.data[i] / 255.0;
      if (seg.data[i] != frame.semantic.data[i] &&
          IsPlantClass(FromId(frame.semantic.data[i]))) {
        wrong += c, ++n_wrong;
        continue;
      }
      if (seg.data[i] != frame.semantic.data[i]) continue;
      const uint8_t l = seg.data[i];
      const bool edge = seg.at(u - 1, v) != l || seg.at(u + 1, v) != l || seg.at(u, v - 1) != l ||
                        seg.at(u, v + 1) != l;
      if (edge) {
        right_edge += c, ++n_edge;
      } else {
        right_inside += c, ++n_inside;
      }
    }
  }
  right_inside /= n_inside;
  right_edge /= n_edge;
  wrong /= n_wrong;
  std::printf("[calib] confidence: correct interior %.2f, correct on boundaries %.2f, wrong %.2f\n",
              right_inside, right_edge, wrong);
  EXPECT_GT(right_inside, 0.85);
  EXPECT_GT(right_inside, right_edge + 0.15);
  EXPECT_GT(right_inside, wrong + 0.25);
}

TEST(SegmentationErrors, SameSeedSameImages) {
  const CameraIntrinsics k = Camera();
  const Pose X_WC = VineViews()[3];
  const RenderedFrame frame = EmbreeRenderer(VineScene()).Render(X_WC, k);
  const SegmentationParams p = SegmentationParams::FromPreset("moderate");
  LabelImage s1, s2, s3;
  ConfidenceImage c1, c2, c3;
  Rng r1(9), r2(9), r3(10);
  SegmentationErrorModel(p, 5).Apply(frame, k, X_WC, r1, &s1, &c1);
  SegmentationErrorModel(p, 5).Apply(frame, k, X_WC, r2, &s2, &c2);
  SegmentationErrorModel(p, 6).Apply(frame, k, X_WC, r3, &s3, &c3);
  EXPECT_EQ(s1.data, s2.data);
  EXPECT_EQ(c1.data, c2.data);
  EXPECT_NE(s1.data, s3.data);
}

TEST(SegmentationParams, BadEntriesAreNamed) {
  auto message = [](const std::string& yaml) {
    try {
      ReadConfigNode<SegmentationParams>(YAML::Load(yaml), "exp.yaml", "segmentation");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("preset: deeplab\n");
  EXPECT_NE(m.find("deeplab"), std::string::npos) << m;
  EXPECT_NE(m.find("vid2cuts_ddrnet"), std::string::npos) << m;
  m = message("preset: vid2cuts_ddrnet\nconfusion: ['cane>bud 0.1']\n");
  EXPECT_NE(m.find("cane>bud 0.1"), std::string::npos) << m;
  m = message("preset: vid2cuts_ddrnet\nconfusion: ['cane>spur 0.9']\n");
  EXPECT_NE(m.find("cane"), std::string::npos) << m;
  EXPECT_NE(m.find("recall"), std::string::npos) << m;
  m = message("preset: pepper_paper\nclasses: [stem, petiole, leaf, twig]\n");
  EXPECT_NE(m.find("twig"), std::string::npos) << m;
  m = message("preset: pepper_paper\nrecall: [0.9, 0.9]\n");
  EXPECT_NE(m.find("recall"), std::string::npos) << m;
}

// Secondary labels (wound, dry, bud) of the vine's views: true pixels,
// predicted ones, and predicted ones that are false or off the wood.
struct SecondaryCounts {
  std::array<double, 3> truth{}, predicted{}, false_or_off_wood{};
};
constexpr uint8_t kFlags[3] = {kSecondaryWound, kSecondaryDry, kSecondaryBud};

// A cane-pruned vine as in the Vid2Cuts vineyards, with more dry wood than
// the default, and 12 views of its head (old cut wounds, dry stubs) and of
// the canes beside it (buds).
struct SecondaryVine {
  Scene scene;
  std::vector<Pose> views;
};
const SecondaryVine& Vid2CutsVine() {
  static const SecondaryVine v = [] {
    plants::GrapevineParams gp;
    gp.ApplyPreset("field_cane_pruned");
    gp.dry_probability = 0.4;
    const plants::PlantModel plant = plants::GrowGrapevine(gp, agronomy::PruningRules{}, 4);
    SecondaryVine out;
    out.scene = AssembleScene(SceneParams{}, plant);
    Vec3 head = Vec3::Zero();
    for (const plants::Organ& o : plant.organs)
      if (o.cls == SemanticClass::kTrunk) head = o.skeleton.back().head<3>();
    for (int i = 0; i < 12; ++i) {
      const Vec3 target = head + Vec3(0.15 * std::sin(0.9 * i), 0.0, 0.06 * std::cos(1.7 * i));
      const Vec3 eye = target + Vec3(0.1 * std::cos(1.1 * i), 0.4, 0.08 * std::sin(0.6 * i));
      out.views.push_back(LookAt(eye, target));
    }
    return out;
  }();
  return v;
}

SecondaryCounts MeasureSecondary(const SegmentationParams& params, uint64_t seed,
                                 bool expect_truth = false) {
  const CameraIntrinsics k = Camera();
  const Scene& scene = Vid2CutsVine().scene;
  const EmbreeRenderer renderer(scene);
  SegmentationErrorModel model(params, seed);
  Rng rng(seed + 1), secondary_rng(seed + 2);
  SecondaryCounts n;
  LabelImage seg, truth, predicted;
  ConfidenceImage conf;
  for (const Pose& X_WC : Vid2CutsVine().views) {
    const RenderedFrame frame = renderer.Render(X_WC, k);
    model.Apply(frame, k, X_WC, rng, &seg, &conf);
    LabelTrueSecondary(scene.secondary, frame.depth, frame.instance, k, X_WC, &truth);
    model.ApplySecondary(frame, truth, seg, k, X_WC, secondary_rng, &predicted);
    if (expect_truth) {
      EXPECT_EQ(predicted.data, truth.data);
    }
    for (size_t i = 0; i < seg.data.size(); ++i) {
      for (int b = 0; b < 3; ++b) {
        const bool t = truth.data[i] & kFlags[b], p = predicted.data[i] & kFlags[b];
        n.truth[size_t(b)] += t;
        n.predicted[size_t(b)] += p;
        n.false_or_off_wood[size_t(b)] += p && (!t || !IsPlantClass(FromId(seg.data[i])));
      }
    }
  }
  return n;
}

TEST(SecondaryLabels, PerfectIsTheTruth) {
  const SegmentationParams perfect = SegmentationParams::FromPreset("perfect");
  EXPECT_EQ(perfect.secondary_classes, (std::vector<std::string>{"wound", "dry", "bud"}));
  EXPECT_EQ(perfect.secondary_recall, (std::vector<double>{1.0, 1.0, 1.0}));
  const SecondaryCounts n = MeasureSecondary(perfect, 3, true);
  std::printf("[calib] true secondary px over 12 views: wound %.0f, dry %.0f, bud %.0f\n", n.truth[0],
              n.truth[1], n.truth[2]);
  EXPECT_GT(n.truth[0], 1000) << "the vine shows its cut wounds";
  EXPECT_GT(n.truth[1], 1000) << "the vine shows dry wood";
  EXPECT_GT(n.truth[2], 1000) << "the vine shows its buds";
}

TEST(SecondaryLabels, Vid2CutsDdrnetMeetsThePaperRecalls) {
  // Vid2Cuts table 3: recall of cut wounds 0.17, dry 0.09, buds 0.03.
  const SegmentationParams p = SegmentationParams::FromPreset("vid2cuts_ddrnet");
  EXPECT_EQ(p.secondary_classes, (std::vector<std::string>{"wound", "dry", "bud"}));
  const SecondaryCounts n = MeasureSecondary(p, 17);
  const double paper[3] = {0.17, 0.09, 0.03};
  const char* names[3] = {"wound", "dry", "bud"};
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(n.false_or_off_wood[size_t(b)], 0) << names[b] << ": no false positives, only on wood";
    ASSERT_GT(n.truth[size_t(b)], 1000) << names[b];
    const double recall = n.predicted[size_t(b)] / n.truth[size_t(b)];
    std::printf("[calib] vid2cuts_ddrnet %-5s recall %.3f target %.2f (%.0f true px)\n", names[b], recall,
                paper[b], n.truth[size_t(b)]);
    EXPECT_NEAR(recall, paper[b], 0.3 * paper[b] + 0.005) << names[b];
  }
  // Bud recall 0.03 on its own, with a perfect primary network.
  SegmentationParams buds = SegmentationParams::FromPreset("perfect");
  buds.secondary_recall = {1.0, 1.0, 0.03};
  const SecondaryCounts m = MeasureSecondary(buds, 5);
  ASSERT_GT(m.truth[2], 1000);
  EXPECT_NEAR(m.predicted[2] / m.truth[2], 0.03, 0.01);
  EXPECT_EQ(m.predicted[0], m.truth[0]);
  EXPECT_EQ(m.false_or_off_wood[2], 0);
}

TEST(SecondaryLabels, NetworksWithoutTheSecondaryMaskPredictNone) {
  for (const char* preset : {"pepper_paper", "moderate"}) {
    const SegmentationParams p = SegmentationParams::FromPreset(preset);
    EXPECT_TRUE(p.secondary_classes.empty()) << preset;
  }
  SegmentationParams p = SegmentationParams::FromPreset("perfect");
  p.secondary_classes = {"bud"};
  p.secondary_recall = {1.0};
  const SecondaryCounts n = MeasureSecondary(p, 3);
  EXPECT_EQ(n.predicted[0], 0);
  EXPECT_EQ(n.predicted[1], 0);
  EXPECT_EQ(n.predicted[2], n.truth[2]);
}

// Which buds a network finds stays the same in nearby views (world-anchored
// patches, per-organ bias), and changes with the seed.
TEST(SecondaryLabels, MissesStayWithTheSameBudsAcrossNearbyViews) {
  const CameraIntrinsics k = Camera();
  const Scene& scene = Vid2CutsVine().scene;
  const EmbreeRenderer renderer(scene);
  SegmentationParams p = SegmentationParams::FromPreset("perfect");
  p.secondary_recall = {1.0, 1.0, 0.3};
  // Two views 2 cm apart.
  const Pose a = Vid2CutsVine().views[0];
  Pose b = a;
  b.translation() += Vec3(0.02, 0.0, 0.01);
  // Share of each bud's pixels predicted bud, for buds seen well.
  auto found = [&](SegmentationErrorModel& model, const Pose& X_WC) {
    const RenderedFrame f = renderer.Render(X_WC, k);
    LabelImage seg, truth, predicted;
    ConfidenceImage conf;
    Rng rng(1), secondary_rng(2);
    model.Apply(f, k, X_WC, rng, &seg, &conf);
    LabelTrueSecondary(scene.secondary, f.depth, f.instance, k, X_WC, &truth);
    model.ApplySecondary(f, truth, seg, k, X_WC, secondary_rng, &predicted);
    std::map<uint16_t, std::pair<double, double>> n;
    for (size_t i = 0; i < truth.data.size(); ++i) {
      if (!(truth.data[i] & kSecondaryBud)) continue;
      n[f.instance.data[i]].first += bool(predicted.data[i] & kSecondaryBud);
      n[f.instance.data[i]].second += 1;
    }
    std::map<uint16_t, double> share;
    for (const auto& [id, c] : n)
      if (c.second >= 10) share[id] = c.first / c.second;
    return share;
  };
  SegmentationErrorModel model(p, 41), other(p, 42);
  const auto sa = found(model, a), sb = found(model, b), sc = found(other, b);
  double same = 0, reseeded = 0;
  int buds = 0;
  for (const auto& [id, share] : sa) {
    if (!sb.count(id) || !sc.count(id)) continue;
    same += std::abs(share - sb.at(id));
    reseeded += std::abs(share - sc.at(id));
    ++buds;
  }
  std::printf("[calib] per-bud found share differs by %.3f between nearby views, %.3f with another "
              "seed (%d buds)\n",
              same / std::max(buds, 1), reseeded / std::max(buds, 1), buds);
  ASSERT_GE(buds, 8);
  EXPECT_LT(same, 0.6 * reseeded);
}

// The secondary stream is separate: changing the secondary model leaves the
// depth, the primary segmentation, its confidence and the poses as they were.
TEST(SecondaryLabels, SeededAndLeaveThePrimaryImagesAlone) {
  const Scene& scene = Vid2CutsVine().scene;
  std::vector<TimedPose> poses;
  const std::vector<Pose>& views = Vid2CutsVine().views;
  for (size_t i = 0; i < 4; ++i) poses.push_back({double(i), views[i * 5]});
  SensorParams sensors;
  sensors.camera = CameraParams::FromPreset("realsense_d405");
  sensors.segmentation = SegmentationParams::FromPreset("vid2cuts_ddrnet");
  sensors.segmentation.secondary_recall = {0.5, 0.5, 0.5};
  sensors.pose = PoseNoiseParams::FromPreset("odometry");
  SensorParams other = sensors;
  other.segmentation.secondary_recall = {0.2, 1.0, 0.8};
  Rng r1(7), r2(7), r3(7);
  const Dataset d1 = RenderDataset(scene, sensors, poses, r1);
  const Dataset d2 = RenderDataset(scene, sensors, poses, r2);
  const Dataset d3 = RenderDataset(scene, other, poses, r3);
  size_t flagged = 0;
  bool differs = false;
  for (size_t k = 0; k < poses.size(); ++k) {
    const SensorFrame &a = d1.sensors.frames[k], &b = d2.sensors.frames[k], &c = d3.sensors.frames[k];
    EXPECT_EQ(a.secondary.data, b.secondary.data);
    EXPECT_EQ(a.depth.data, c.depth.data);
    EXPECT_EQ(a.segmentation.data, c.segmentation.data);
    EXPECT_EQ(a.confidence.data, c.confidence.data);
    EXPECT_TRUE(a.X_WC.matrix() == c.X_WC.matrix());
    for (uint8_t bits : a.secondary.data) flagged += bits != 0;
    differs = differs || a.secondary.data != c.secondary.data;
  }
  EXPECT_GT(flagged, 50u);
  EXPECT_TRUE(differs);
}

TEST(SegmentationParams, BadSecondaryEntriesAreNamed) {
  auto message = [](const std::string& yaml) {
    try {
      ReadConfigNode<SegmentationParams>(YAML::Load(yaml), "exp.yaml", "segmentation");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = message("secondary_classes: [bud, scar]\nsecondary_recall: [0.1, 0.2]\n");
  EXPECT_NE(m.find("secondary_classes"), std::string::npos) << m;
  EXPECT_NE(m.find("scar"), std::string::npos) << m;
  EXPECT_NE(m.find("wound, dry, bud"), std::string::npos) << m;
  m = message("secondary_classes: [bud, bud]\nsecondary_recall: [0.1, 0.2]\n");
  EXPECT_NE(m.find("listed twice"), std::string::npos) << m;
  m = message("secondary_classes: [bud]\n");
  EXPECT_NE(m.find("secondary_recall (3 values)"), std::string::npos) << m;
  m = message("secondary_recall: [0.1, 1.5, 0.2]\n");
  EXPECT_NE(m.find("secondary_recall"), std::string::npos) << m;
  EXPECT_NE(m.find("1.5"), std::string::npos) << m;
  EXPECT_EQ(message("preset: vid2cuts_ddrnet\nsecondary_recall: [0.2, 0.1, 0.05]\n"), "no error");
}

}  // namespace
}  // namespace pb::sim
