#include "plants/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/plot_layout.h"
#include "plants/plant_sketch.h"

namespace pb::plants {
namespace {

constexpr int kMargin = 24, kGap = 36, kTitle = 44, kLegend = 64;
constexpr double kPad = 0.08;  // m of air around the plant in each panel

// Drawn in RGB order into the RgbImage's pixels (OpenCV treats channels alike).
cv::Scalar Rgb(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[0], c[1], c[2]); }

// Bounds of the plant and its trellis, and the trellis posts' x.
struct Extent {
  Vec3 lo, hi;
  std::vector<double> posts;
};

Extent PlantExtent(const PlantModel& plant) {
  PlotBounds bounds;
  for (const Organ& o : plant.organs) {
    for (const auto& q : o.skeleton) bounds.Extend(q.head<3>(), q[3]);
    if (o.skeleton.empty() && o.mesh.empty()) bounds.Extend(o.position, o.radius);
    for (const Vec3& v : o.mesh.vertices) bounds.Extend(v, 0.0);
  }
  if (plant.pot) {
    bounds.Extend(plant.pot->base, 0.5 * plant.pot->top_diameter);
    bounds.Extend(plant.pot->base + Vec3(0, 0, plant.pot->height), 0.5 * plant.pot->top_diameter);
  }
  if (bounds.Empty()) bounds.lo = bounds.hi = Vec3::Zero();
  Extent e;
  if (plant.trellis) {
    const Trellis& t = *plant.trellis;
    for (const Wire& w : t.wires) bounds.Extend(Vec3(bounds.lo.x(), w.y, w.z), 0.5 * w.diameter);
    bounds.lo.x() = std::min(bounds.lo.x(), -0.5 * t.vine_spacing);
    bounds.hi.x() = std::max(bounds.hi.x(), 0.5 * t.vine_spacing);
    e.posts = PostPositions(t, bounds.lo.x() - 0.5 * t.post_diameter, bounds.hi.x() + 0.5 * t.post_diameter);
    if (!e.posts.empty()) bounds.hi.z() = std::max(bounds.hi.z(), t.post_height);
  }
  bounds.lo.z() = std::min(bounds.lo.z(), 0.0);
  bounds.Pad(kPad);
  // The side view is at least half a metre wide, centred on the plant.
  if (bounds.hi.y() - bounds.lo.y() < 0.5) {
    const double c = 0.5 * (bounds.lo.y() + bounds.hi.y());
    bounds.lo.y() = c - 0.25;
    bounds.hi.y() = c + 0.25;
  }
  e.lo = bounds.lo;
  e.hi = bounds.hi;
  return e;
}

// The two panels side by side, `height_px` tall; the picture's size.
PreviewLayout MakeLayout(const Extent& e, int height_px, int* width, int* height, int* front_w, int* side_w) {
  PreviewLayout L;
  L.scale = height_px / (e.hi.z() - e.lo.z());
  L.x0 = e.lo.x();
  L.y0 = e.lo.y();
  L.z0 = e.lo.z();
  *front_w = int(std::ceil(L.scale * (e.hi.x() - e.lo.x())));
  *side_w = int(std::ceil(L.scale * (e.hi.y() - e.lo.y())));
  L.front_left = kMargin;
  L.side_left = kMargin + *front_w + kGap;
  L.bottom = kTitle + height_px;
  *width = L.side_left + *side_w + kMargin;
  *height = L.bottom + kLegend;
  return L;
}

// A winter sky fading toward the horizon, and the soil, in each panel.
void DrawBackdrop(cv::Mat& img, const PreviewLayout& L, int front_w, int side_w) {
  for (int view = 0; view < 2; ++view) {
    const int left = view == 0 ? L.front_left : L.side_left, w = view == 0 ? front_w : side_w;
    const int ground = int(L.bottom - L.scale * (0.0 - L.z0));
    for (int v = kTitle; v < ground; ++v) {
      const double u = double(v - kTitle) / std::max(1, ground - kTitle);
      cv::line(img, {left, v}, {left + w, v}, cv::Scalar(214 + 14 * u, 228 - 4 * u, 238 - 10 * u));
    }
    cv::rectangle(img, {left, ground}, {left + w, L.bottom}, cv::Scalar(140, 115, 95), cv::FILLED);
    cv::rectangle(img, {left, kTitle}, {left + w, L.bottom}, cv::Scalar(120, 120, 120), 1);
  }
}

// Posts, the plant's pot under the trunk and the wires, per view.
void AddTrellisItems(const PlantModel& plant, const Extent& e, double scale, std::vector<SketchItem> items[2]) {
  using Kind = SketchItem::Kind;
  auto of = [](const std::array<uint8_t, 3>& c) { return SketchColour{double(c[0]), double(c[1]), double(c[2])}; };
  const Trellis& t = *plant.trellis;
  const auto post = ClassColor(SemanticClass::kPost);
  // Posts stand in front of the vine in the side view: drawn behind it there.
  for (double x : e.posts) {
    const Vec3 a(x, 0, 0), b(x, 0, t.post_height);
    items[0].push_back({0.0, Kind::kSegment, a, b, 0.5 * t.post_diameter, of(post)});
    items[1].push_back({-1e9, Kind::kSegment, a, b, 0.5 * t.post_diameter, of(Pale(post))});
  }
  if (t.pot_diameter > 0 && !plant.organs.empty() && !plant.organs.front().skeleton.empty()) {
    // Under the trunk, its front face hiding the trunk's foot.
    const Vec3 foot = plant.organs.front().skeleton.front().head<3>();
    const Vec3 a(foot.x(), foot.y(), 0.0), b(foot.x(), foot.y(), t.pot_height);
    const double rp = 0.5 * t.pot_diameter;
    const auto pot = of(ClassColor(SemanticClass::kPot));
    items[0].push_back({foot.y() + rp, Kind::kBox, a, b, rp, pot});
    items[1].push_back({foot.x() + rp, Kind::kBox, a, b, rp, pot});
  }
  // Wires run along the row: lines in the front view, dots in the side view.
  const auto wire = of(ClassColor(SemanticClass::kWire));
  for (const Wire& w : t.wires) {
    items[0].push_back(
        {w.y, Kind::kSegment, Vec3(e.lo.x(), w.y, w.z), Vec3(e.hi.x(), w.y, w.z), 0.5 * w.diameter, wire});
    items[1].push_back({1e9, Kind::kDisc, Vec3(0, w.y, w.z), Vec3(0, w.y, w.z),
                        std::max(0.5 * w.diameter, 4.0 / scale), SketchColour{110, 110, 120}});
  }
}

// The plant's own pot, its front face hiding the stem's foot in the soil.
void AddPotItems(const Pot& p, std::vector<SketchItem> items[2]) {
  const Vec3 a = p.base, b = p.base + Vec3(0, 0, p.height);
  const double rp = 0.5 * p.top_diameter;
  const auto c = ClassColor(SemanticClass::kPot);
  const SketchColour pot{double(c[0]), double(c[1]), double(c[2])};
  items[0].push_back({p.base.y() + rp, SketchItem::Kind::kBox, a, b, rp, pot});
  items[1].push_back({p.base.x() + rp, SketchItem::Kind::kBox, a, b, rp, pot});
}

// Cuts: a bar across the branch and a ring, coloured by type.
void DrawCuts(cv::Mat& img, const PreviewLayout& L, const PlantModel& plant) {
  for (const agronomy::Cut& cut : plant.cuts) {
    for (int view = 0; view < 2; ++view) {
      const Eigen::Vector2d c = L.Project(cut.position, view);
      const Eigen::Vector2d t = L.Project(cut.position + 0.01 * cut.axis, view) - c;
      const double half = std::max(7.0, 1.8 * cut.diameter * L.scale);
      const cv::Scalar color = Rgb(CutColor(cut.type));
      if (t.norm() > 0.3) {
        const Eigen::Vector2d n = Eigen::Vector2d(-t.y(), t.x()).normalized() * half;
        cv::line(img, cv::Point2d(c.x() - n.x(), c.y() - n.y()), cv::Point2d(c.x() + n.x(), c.y() + n.y()),
                 color, 2, cv::LINE_AA);
      } else {  // the branch points at the viewer: a cross
        cv::drawMarker(img, cv::Point2d(c.x(), c.y()), color, cv::MARKER_CROSS, int(2 * half), 2,
                       cv::LINE_AA);
      }
      cv::circle(img, cv::Point2d(c.x(), c.y()), int(half) + 3, color, 1, cv::LINE_AA);
    }
  }
}

// The title, shrunk to fit narrow pictures, and the panel names.
void DrawTitle(cv::Mat& img, const PreviewLayout& L, const PlantModel& plant) {
  // The generator's parameters sit under the species' name.
  const Json empty = Json::object();
  const Json& gen = plant.params.contains(plant.species) ? plant.params.at(plant.species) : empty;
  const std::string training = gen.contains("training") ? gen.at("training").get<std::string>() : std::string();
  const std::string preset = gen.contains("preset") ? gen.at("preset").get<std::string>() : std::string();
  std::string title = plant.species + " seed " + std::to_string(plant.seed);
  if (!training.empty()) title += ", " + training;
  if (!preset.empty() && preset != "none") title += " (" + preset + ")";
  if (plant.params.contains("drawn") && plant.params.at("drawn").contains("growth_stage"))
    title += ", stage " + FormatDouble(std::round(plant.params.at("drawn").at("growth_stage").get<double>() * 100) / 100);
  if (plant.species == "pepper") {
    size_t petioles = 0;
    for (const Organ& o : plant.organs) petioles += o.cls == SemanticClass::kPetiole;
    title += ": " + std::to_string(petioles) + " petioles, " + std::to_string(plant.cuts.size()) + " cuts";
  } else {
    title += ": " + std::to_string(plant.regions.size()) + " pruning regions, " +
             std::to_string(plant.cuts.size()) + " cuts";
  }
  int baseline = 0;
  const double title_w = cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, 0.7, 2, &baseline).width;
  const double font = 0.7 * std::min(1.0, (img.cols - 2 * kMargin) / title_w);
  cv::putText(img, title, {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(30, 30, 30),
              font < 0.5 ? 1 : 2, cv::LINE_AA);
  cv::putText(img, "front (from +y)", {L.front_left + 6, kTitle + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::putText(img, "side (from +x)", {L.side_left + 6, kTitle + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
}

// The classes drawn, and the cut types marked.
void DrawLegend(cv::Mat& img, const PreviewLayout& L, const PlantModel& plant) {
  std::set<SemanticClass> classes;
  for (const Organ& o : plant.organs) classes.insert(o.cls);
  if (plant.trellis) classes.insert(SemanticClass::kWire);
  int x = kMargin;
  const int row1 = L.bottom + 24, row2 = L.bottom + 50;
  for (SemanticClass c : classes) {
    cv::rectangle(img, {x, row1 - 11}, {x + 14, row1 + 3}, Rgb(ClassColor(c)), cv::FILLED);
    cv::putText(img, std::string(ClassName(c)), {x + 19, row1}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    x += 28 + 10 * int(ClassName(c).size());
  }
  x = kMargin;
  if (!plant.cuts.empty() && !EveryPetioleCut(plant)) {
    cv::putText(img, "pale: removed by the cuts", {x, row2}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    x += 240;
  }
  std::set<agronomy::CutType> types;
  for (const agronomy::Cut& cut : plant.cuts) types.insert(cut.type);
  for (agronomy::CutType t : types) {
    cv::line(img, {x, row2 - 4}, {x + 14, row2 - 4}, Rgb(CutColor(t)), 3, cv::LINE_AA);
    const std::string name = "cut: " + std::string(agronomy::CutTypeName(t));
    cv::putText(img, name, {x + 19, row2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40), 1,
                cv::LINE_AA);
    x += 28 + 10 * int(name.size());
  }
}

}  // namespace

std::array<uint8_t, 3> CutColor(agronomy::CutType type) {
  using agronomy::CutType;
  switch (type) {
    case CutType::kBaseBud:
      return {255, 120, 0};
    case CutType::kSpur:
      return {230, 0, 40};
    case CutType::kReplacement:
      return {200, 0, 160};
    case CutType::kRemoval:
      return {0, 70, 230};
    case CutType::kFutureSpur:
      return {230, 0, 40};
    case CutType::kRemoveOneYear:
      return {0, 70, 230};
    case CutType::kRemoveTwoYear:
      return {120, 0, 200};
    case CutType::kRemoveDry:
      return {20, 20, 20};
    case CutType::kPetiole:
      return {0, 160, 80};
  }
  return {0, 0, 0};
}

PlotPanel PreviewLayout::Panel(int view) const {
  PlotPanel p;
  p.h_axis = view == 0 ? 0 : 1;
  p.v_axis = 2;
  p.scale = scale;
  p.h0 = view == 0 ? x0 : y0;
  p.v0 = z0;
  p.left = view == 0 ? front_left : side_left;
  p.row0 = bottom;
  return p;
}

Eigen::Vector2d PreviewLayout::Project(const Vec3& p, int view) const { return Panel(view).Project(p); }

RgbImage RenderPreview(const PlantModel& plant, int height_px, PreviewLayout* layout_out) {
  PB_CHECK(height_px >= 100, "preview height too small");
  const Extent extent = PlantExtent(plant);
  int width = 0, height = 0, front_w = 0, side_w = 0;
  const PreviewLayout L = MakeLayout(extent, height_px, &width, &height, &front_w, &side_w);
  RgbImage out(width, height, Rgb8{250, 250, 250});
  cv::Mat img(out.height, out.width, CV_8UC3, out.data.data());
  DrawBackdrop(img, L, front_w, side_w);

  // Items, per view, drawn far to near.
  std::vector<SketchItem> items[2];
  if (plant.trellis) AddTrellisItems(plant, extent, L.scale, items);
  if (plant.pot) AddPotItems(*plant.pot, items);
  AddOrganItems(plant, OrganStyle{.show_pruning = true}, items);
  for (int view = 0; view < 2; ++view) {
    std::stable_sort(items[view].begin(), items[view].end(),
                     [](const SketchItem& a, const SketchItem& b) { return a.depth < b.depth; });
    DrawSketchItems(out, L.Panel(view), items[view]);
  }

  DrawCuts(img, L, plant);
  DrawTitle(img, L, plant);
  DrawLegend(img, L, plant);
  if (layout_out) *layout_out = L;
  return out;
}

void WritePreviewPng(const std::filesystem::path& path, const PlantModel& plant) {
  WritePng(path, RenderPreview(plant));
}

}  // namespace pb::plants
