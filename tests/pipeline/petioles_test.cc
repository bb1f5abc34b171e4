// The pepper path on a ray-cast synthetic pepper plant (synthetic.h):
// petioles found and attached to the stem, cuts where the deleafing rules
// put them on the true plant, ranks by height, crop detection.
#include "pipeline/petioles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/pipeline.h"
#include "plants/agronomy/pruning_rules.h"
#include "tests/pipeline/synthetic.h"

namespace pb::pipeline {
namespace {

using agronomy::Cut;
using agronomy::GraphOrgan;
using agronomy::PlantGraph;

// Views of the plant from 0.5 m at the given azimuths (degrees from +y, the
// side a robot works from), each from 15 degrees above and 10 below.
SensorStream RenderPlant(const testing::Scene& scene, const std::vector<double>& azimuths_deg) {
  SensorStream stream;
  stream.camera.width = 640;
  stream.camera.height = 480;
  stream.camera.fx = stream.camera.fy = 570;
  stream.camera.cx = 319.5;
  stream.camera.cy = 239.5;
  const Vec3 target(0, 0, 0.17);
  double t = 0;
  for (double az : azimuths_deg)
    for (double el : {15.0, -10.0}) {
      const double a = az * M_PI / 180, e = el * M_PI / 180;
      const Vec3 dir(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e));
      SensorFrame frame = testing::RenderFrame(scene, stream.camera, LookAt(target + 0.5 * dir, target));
      frame.timestamp = t += 1.0;
      stream.frames.push_back(std::move(frame));
    }
  return stream;
}

// The synthetic plant as the true plant graph of deleafing.h: stems with
// radii, petioles from the stem axis, fruits.
PlantGraph TrueGraph(const testing::PepperPlant& plant) {
  PlantGraph graph;
  for (size_t k = 0; k < plant.stem_axes.size(); ++k) {
    GraphOrgan stem;
    stem.cls = SemanticClass::kStem;
    stem.parent = plant.stem_parent[k];
    stem.attach_s = plant.stem_attach_s[k];
    stem.axis = Polyline(plant.stem_axes[k]);
    stem.radius = plant.stem_radii[k];
    graph.organs.push_back(stem);
  }
  for (size_t k = 0; k < plant.petiole_axes.size(); ++k) {
    GraphOrgan petiole;
    petiole.cls = SemanticClass::kPetiole;
    petiole.parent = plant.petiole_stem[k];
    petiole.attach_s = plant.petiole_attach_s[k];
    petiole.axis = Polyline(plant.petiole_axes[k]);
    petiole.radius.assign(plant.petiole_axes[k].size(), plant.petiole_radius[k]);
    petiole.diameter = 2 * plant.petiole_radius[k];
    graph.organs.push_back(petiole);
  }
  for (size_t k = 0; k < plant.fruit_centres.size(); ++k) {
    GraphOrgan fruit;
    fruit.cls = SemanticClass::kFruit;
    fruit.position = plant.fruit_centres[k];
    fruit.diameter = 2 * plant.fruit_radii[k];
    graph.organs.push_back(fruit);
  }
  for (size_t i = 0; i < graph.organs.size(); ++i) graph.organs[i].id = int(i);
  graph.LinkChildren();
  return graph;
}

// The estimated petiole whose axis runs nearest the true petiole's from 1 to
// 4 cm along it (mean distance of those true axis points from the estimated
// axis, at most 3 mm), or -1.
int MatchPetiole(const PlantGraph& graph, const std::vector<Vec3>& truth, double* mean = nullptr) {
  int best = -1;
  double best_d = 0.003;
  for (const GraphOrgan& o : graph.organs) {
    if (o.cls != SemanticClass::kPetiole) continue;
    double sum = 0;
    int n = 0;
    for (const Vec3& p : truth) {
      const double s = testing::ArcLengthOf(truth, p);
      if (s < 0.01 || s > 0.04) continue;
      double d;
      o.axis.Project(p, &d);
      sum += d;
      ++n;
    }
    if (n > 0 && sum / n < best_d) {
      best_d = sum / n;
      best = o.id;
    }
  }
  if (mean) *mean = best_d;
  return best;
}

const Cut* CutOn(const std::vector<Cut>& cuts, int organ) {
  for (const Cut& c : cuts)
    if (c.organ == organ) return &c;
  return nullptr;
}

PipelineParams PepperParamsFor(const std::string& crop) {
  PipelineParams params;
  params.crop = crop;
  return params;
}

// All around the plant, so every petiole is seen; the third petiole's
// middle is inside a leaf, so it is seen in two pieces.
TEST(PepperPath, EveryPetioleIsFoundAttachedAndCutWhereTheRulesSay) {
  testing::PepperPlantOptions options;
  options.hidden_petiole = 2;
  const testing::PepperPlant plant = testing::MakePepperPlant(options);
  const SensorStream stream = RenderPlant(plant.scene, {0, 45, 90, 135, 180, 225, 270, 315});
  const agronomy::PruningRules rules;  // deleafing policy all: a cut on every petiole
  const PipelineResult result = RunPipeline(stream, PepperParamsFor("pepper"), rules);
  RecordProperty("pepper_stage_ms", std::to_string(1e3 * result.timings_s.at("pepper")));
  ASSERT_EQ(result.crop, "pepper");
  ASSERT_TRUE(result.timings_s.count("rules"));

  const PlantGraph truth = TrueGraph(plant);
  const std::vector<Cut> true_cuts = agronomy::DeleafPetioles(truth, rules.deleafing);
  ASSERT_EQ(true_cuts.size(), plant.petiole_axes.size());
  const size_t first_true_petiole = plant.stem_axes.size();

  // One estimated petiole per true petiole, each on a stem.
  int estimated = 0;
  for (const GraphOrgan& o : result.graph.organs)
    if (o.cls == SemanticClass::kPetiole) {
      ++estimated;
      ASSERT_GE(o.parent, 0) << "petiole " << o.id;
      EXPECT_EQ(result.graph.organ(o.parent).cls, SemanticClass::kStem);
    }
  EXPECT_EQ(estimated, int(plant.petiole_axes.size()));
  std::vector<int> matched;
  for (size_t k = 0; k < plant.petiole_axes.size(); ++k) {
    SCOPED_TRACE("true petiole " + std::to_string(k));
    double mean = 0;
    const int m = MatchPetiole(result.graph, plant.petiole_axes[k], &mean);
    ASSERT_GE(m, 0);
    EXPECT_LT(mean, 0.0015);
    EXPECT_EQ(std::count(matched.begin(), matched.end(), m), 0) << "two truths on one petiole";
    matched.push_back(m);
    // Attached on the stem axis where it truly leaves the stem.
    const GraphOrgan& est = result.graph.organ(m);
    EXPECT_LT((est.axis.points().front() - plant.petiole_axes[k].front()).norm(), 0.003);

    // The rules' cut on the estimate is where they put it on the truth.
    const Cut* true_cut = CutOn(true_cuts, int(first_true_petiole + k));
    const Cut* cut = CutOn(result.cuts, m);
    ASSERT_TRUE(true_cut && cut);
    EXPECT_LT((cut->position - true_cut->position).norm(), 0.005);
    EXPECT_EQ(cut->rank, true_cut->rank) << "ranks follow heights";
    EXPECT_EQ(cut->lowest, true_cut->lowest);
  }
  // The lowest petiole's cut, closer still (the stem is thickest there).
  const Cut& lowest = *std::find_if(result.cuts.begin(), result.cuts.end(),
                                    [](const Cut& c) { return c.lowest; });
  EXPECT_EQ(lowest.organ, matched[0]);
  EXPECT_LT((lowest.position - true_cuts[0].position).norm(), 0.003);

  // The petiole seen in two pieces is one petiole reaching its tip.
  const GraphOrgan& hidden = result.graph.organ(matched[2]);
  const double true_length = Polyline(plant.petiole_axes[2]).length();
  EXPECT_GT(hidden.axis.length(), true_length - 0.008);
  // The petiole on a fork branch hangs from the stem organ running along
  // that branch (a forking stem is its longest path, main stem and one
  // branch, with the other branches on it).
  const GraphOrgan& on_branch = result.graph.organ(matched.back());
  double d;
  result.graph.organ(on_branch.parent).axis.Project(plant.petiole_axes.back().front(), &d);
  EXPECT_LT(d, 0.001);
  EXPECT_EQ(std::count_if(result.graph.organs.begin(), result.graph.organs.end(),
                          [](const GraphOrgan& o) { return o.cls == SemanticClass::kStem; }),
            2);

  // The fruit: centre and size from the visible side.
  int fruits = 0;
  for (const GraphOrgan& o : result.graph.organs)
    if (o.cls == SemanticClass::kFruit) {
      ++fruits;
      EXPECT_LT((o.position - plant.fruit_centres[0]).norm(), 0.003);
      EXPECT_NEAR(o.diameter, 2 * plant.fruit_radii[0], 0.002);
    }
  EXPECT_EQ(fruits, 1);
}

TEST(PepperPath, AutoPicksPepperForAPepperAndGrapevineOtherwise) {
  const testing::PepperPlant plant = testing::MakePepperPlant();
  const SensorStream stream = RenderPlant(plant.scene, {0, 120, 240});
  const PipelineResult result = RunPipeline(stream, PepperParamsFor("auto"), {});
  EXPECT_EQ(result.crop, "pepper");
  EXPECT_FALSE(result.cuts.empty());
  EXPECT_TRUE(result.timings_s.count("pepper"));
  for (const Cut& c : result.cuts) EXPECT_EQ(c.type, agronomy::CutType::kPetiole);

  const testing::SpurRegion vine = testing::MakeSpurRegion({0.008, 0.0064});
  const SemanticCloud vine_cloud = testing::SampleFacing(vine.scene, Vec3(0, 0.4, 1.05), 0.001);
  EXPECT_EQ(ChooseCrop(vine_cloud, "auto"), "grapevine");
  EXPECT_EQ(ChooseCrop({}, "auto"), "grapevine");
  EXPECT_EQ(ChooseCrop(vine_cloud, "pepper"), "pepper");
  EXPECT_EQ(ChooseCrop(result.cloud, "grapevine"), "grapevine");
}

// A robot's scan from one side: petioles growing away from the cameras meet
// the stem behind it, out of sight; each visible petiole still starts on
// the stem, and the lowest one's cut is placed as on the truth.
TEST(PepperPath, OneSidedScanStillAttachesEveryPetiole) {
  const testing::PepperPlant plant = testing::MakePepperPlant();
  const SensorStream stream = RenderPlant(plant.scene, {-60, -30, 0, 30, 60});
  agronomy::PruningRules rules;
  rules.deleafing.policy = "lowest_k";
  const PipelineResult result = RunPipeline(stream, PepperParamsFor("auto"), rules);
  for (size_t k = 0; k < plant.petiole_axes.size(); ++k) {
    SCOPED_TRACE("true petiole " + std::to_string(k));
    const int m = MatchPetiole(result.graph, plant.petiole_axes[k]);
    ASSERT_GE(m, 0);
    EXPECT_GE(result.graph.organ(m).parent, 0);
  }
  const std::vector<Cut> true_cuts = agronomy::DeleafPetioles(TrueGraph(plant), rules.deleafing);
  ASSERT_EQ(result.cuts.size(), 1u);
  ASSERT_EQ(true_cuts.size(), 1u);
  EXPECT_TRUE(result.cuts[0].lowest);
  EXPECT_LT((result.cuts[0].position - true_cuts[0].position).norm(), 0.005);
}

TEST(PepperPath, NothingToFindGivesAnEmptyGraph) {
  EXPECT_TRUE(BuildPepperGraph({}, {}, {}).graph.organs.empty());
  // A vine through the pepper path: no pepper organs, no cuts.
  const testing::SpurRegion vine = testing::MakeSpurRegion({0.008});
  const PepperGraph from_vine =
      BuildPepperGraph(testing::SampleFacing(vine.scene, Vec3(0, 0.4, 1.05), 0.001), {}, {});
  EXPECT_TRUE(from_vine.graph.organs.empty());
  EXPECT_TRUE(from_vine.instances.empty());
  // Petioles without a stem in sight stay unplaced instances.
  testing::PepperPlant plant = testing::MakePepperPlant();
  SemanticCloud cloud = testing::SampleFacing(plant.scene, Vec3(0, 0.5, 0.2), 0.001);
  std::erase_if(cloud, [](const SemanticPoint& p) { return p.cls == ToId(SemanticClass::kStem); });
  const PepperGraph no_stem = BuildPepperGraph(cloud, {}, {});
  EXPECT_TRUE(agronomy::DeleafPetioles(no_stem.graph, {}).empty());
  EXPECT_GT(std::count_if(no_stem.instances.begin(), no_stem.instances.end(),
                          [](const Instance& i) { return i.cls == SemanticClass::kPetiole; }),
            0);
}

TEST(PepperPath, SameCloudSameGraph) {
  const testing::PepperPlant plant = testing::MakePepperPlant();
  const SensorStream stream = RenderPlant(plant.scene, {0, 120, 240});
  const PipelineResult result = RunPipeline(stream, PepperParamsFor("pepper"), {});
  const PepperGraph again = BuildPepperGraph(result.cloud, {}, {});
  ASSERT_EQ(again.graph.organs.size(), result.graph.organs.size());
  for (size_t i = 0; i < again.graph.organs.size(); ++i) {
    EXPECT_EQ(again.graph.organs[i].axis.points(), result.graph.organs[i].axis.points());
    EXPECT_EQ(again.graph.organs[i].parent, result.graph.organs[i].parent);
  }
  EXPECT_EQ(again.instances.size(), result.instances.size());
}

// Segmentation errors of the kind the pepper_paper preset makes, put into
// the fused cloud: a patch of stem labelled petiole (it touches the stem
// but does not leave it: no petiole), and the base of a petiole labelled
// stem (the petiole then touches the stem only through that stub).
TEST(PepperPath, MislabelledStemPatchAndPetioleBase) {
  const testing::PepperPlant plant = testing::MakePepperPlant();
  const SensorStream stream = RenderPlant(plant.scene, {0, 90, 180, 270});
  const PipelineParams params = PepperParamsFor("pepper");
  const PipelineResult clean = RunPipeline(stream, params, {});
  SemanticCloud cloud = clean.cloud;
  const uint8_t kStem = ToId(SemanticClass::kStem), kPetiole = ToId(SemanticClass::kPetiole);
  int patch = 0, stub = 0;
  for (SemanticPoint& p : cloud) {
    const Vec3 q = p.p.cast<double>();
    if (p.cls == kStem && q.z() > 0.12 && q.z() < 0.14 && q.y() > 0) {
      p.cls = kPetiole;
      ++patch;
    }
    if (p.cls == kPetiole && std::hypot(q.x(), q.y()) < 0.008 &&
        (q - plant.petiole_axes[3].front()).norm() < 0.015) {
      p.cls = kStem;
      ++stub;
    }
  }
  ASSERT_GT(patch, 50);
  ASSERT_GT(stub, 10);
  const PepperGraph mislabelled = BuildPepperGraph(cloud, params.cluster, params.pepper);
  const std::vector<Cut> cuts = agronomy::DeleafPetioles(mislabelled.graph, {});
  const std::vector<Cut> true_cuts = agronomy::DeleafPetioles(TrueGraph(plant), {});
  EXPECT_EQ(cuts.size(), plant.petiole_axes.size()) << "one cut per true petiole, none on the patch";
  for (size_t k = 0; k < plant.petiole_axes.size(); ++k) {
    SCOPED_TRACE("true petiole " + std::to_string(k));
    const int m = MatchPetiole(mislabelled.graph, plant.petiole_axes[k]);
    ASSERT_GE(m, 0);
    const Cut* cut = CutOn(cuts, m);
    ASSERT_TRUE(cut);
    EXPECT_LT((cut->position - true_cuts[k].position).norm(), 0.005);
    EXPECT_EQ(cut->rank, true_cuts[k].rank);
  }
}

// The lowest petiole's cut with an L515-like sensor (REFERENCE.md section
// 2: about 4.5 mm of range noise per pixel at 0.5 m, flying pixels on half
// of the silhouette pixels) and a network that paints petiole blobs on the
// leaves, from a robot's scan of the front (18 views): a fused cloud of
// every noisy observation is a shell some 10 mm thick around stem and
// petioles, which puts the stem 2.5 mm too thick and the cut off by more
// than 5 mm; the pipeline's depth filter takes it back to the surfaces.
TEST(PepperPath, LowestCutSurvivesToFDepthNoiseAndLabelBlobs) {
  const testing::PepperPlant plant = testing::MakePepperPlant();
  SensorStream stream = RenderPlant(plant.scene, {-40, -30, -20, -10, 0, 10, 20, 30, 40});
  testing::SensorErrors errors;
  errors.range_sigma = 0.0045;
  errors.flying_pixel_prob = 0.5;
  errors.label_blobs = 20;
  for (SensorFrame& frame : stream.frames) {
    testing::AddSensorErrors(stream.camera, errors, &frame);
    ++errors.seed;
  }
  agronomy::PruningRules rules;
  rules.deleafing.policy = "lowest_k";
  const PipelineResult result = RunPipeline(stream, PepperParamsFor("pepper"), rules);
  const std::vector<Cut> true_cuts = agronomy::DeleafPetioles(TrueGraph(plant), rules.deleafing);
  ASSERT_EQ(true_cuts.size(), 1u);
  ASSERT_EQ(result.cuts.size(), 1u);
  EXPECT_TRUE(result.cuts[0].lowest);
  EXPECT_LT((result.cuts[0].position - true_cuts[0].position).norm(), 0.005);
  // The stem keeps about its true thickness (the shell would add 5+ mm).
  const GraphOrgan& stem = result.graph.organ(result.graph.organ(result.cuts[0].organ).parent);
  std::vector<double> radii = plant.stem_radii[0];
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  EXPECT_NEAR(stem.diameter, 2 * radii[radii.size() / 2], 0.0015);
}

}  // namespace
}  // namespace pb::pipeline
