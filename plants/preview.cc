#include "plants/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "core/file_io.h"

namespace pb::plants {
namespace {

constexpr int kMargin = 24, kGap = 36, kTitle = 44, kLegend = 64;
constexpr double kPad = 0.08;  // m of air around the plant in each panel

cv::Scalar Bgr(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); }

// Dead wood is grey-brown whatever its class.
std::array<uint8_t, 3> WoodColor(const Organ& o) {
  const auto c = ClassColor(o.cls);
  if (!o.dry) return c;
  return {uint8_t(0.35 * c[0] + 0.65 * 130), uint8_t(0.35 * c[1] + 0.65 * 120),
          uint8_t(0.35 * c[2] + 0.65 * 110)};
}

// Something to draw at a depth: a thick segment, a disc or an upright box,
// in one view.
struct Item {
  double depth;   // larger is nearer the viewer
  int kind;       // 0 segment, 1 disc, 2 box (half width `radius` around a..b), 3 triangle a, b, c
  Vec3 a, b;      // segment ends, the disc centre in a, or the box's bottom and top centres
  double radius;  // m
  std::array<uint8_t, 3> color;
  Vec3 c = Vec3::Zero();  // triangles: the third corner
};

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

Eigen::Vector2d PreviewLayout::Project(const Vec3& p, int view) const {
  const double h = view == 0 ? p.x() - x0 : p.y() - y0;
  return {(view == 0 ? front_left : side_left) + scale * h, bottom - scale * (p.z() - z0)};
}

RgbImage RenderPreview(const PlantModel& plant, int height_px, PreviewLayout* layout_out) {
  PB_CHECK(height_px >= 100, "preview height too small");
  // Bounds of the plant and its trellis.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto extend = [&](const Vec3& p, double r) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  };
  for (const Organ& o : plant.organs) {
    for (const auto& q : o.skeleton) extend(q.head<3>(), q[3]);
    if (o.skeleton.empty() && o.mesh.empty()) extend(o.position, o.radius);
    for (const Vec3& v : o.mesh.vertices) extend(v, 0.0);
  }
  if (plant.pot) {
    extend(plant.pot->base, 0.5 * plant.pot->top_diameter);
    extend(plant.pot->base + Vec3(0, 0, plant.pot->height), 0.5 * plant.pot->top_diameter);
  }
  if (!(lo.x() <= hi.x())) lo = hi = Vec3::Zero();
  std::vector<double> posts;
  if (plant.trellis) {
    const Trellis& t = *plant.trellis;
    for (const Wire& w : t.wires) extend(Vec3(lo.x(), w.y, w.z), 0.5 * w.diameter);
    lo.x() = std::min(lo.x(), -0.5 * t.vine_spacing);
    hi.x() = std::max(hi.x(), 0.5 * t.vine_spacing);
    posts = PostPositions(t, lo.x() - 0.5 * t.post_diameter, hi.x() + 0.5 * t.post_diameter);
    if (!posts.empty()) hi.z() = std::max(hi.z(), t.post_height);
  }
  lo.z() = std::min(lo.z(), 0.0);
  lo -= Vec3::Constant(kPad);
  hi += Vec3::Constant(kPad);
  // The side view is at least half a metre wide, centred on the plant.
  if (hi.y() - lo.y() < 0.5) {
    const double c = 0.5 * (lo.y() + hi.y());
    lo.y() = c - 0.25;
    hi.y() = c + 0.25;
  }
  PreviewLayout L;
  L.scale = height_px / (hi.z() - lo.z());
  L.x0 = lo.x();
  L.y0 = lo.y();
  L.z0 = lo.z();
  const int front_w = int(std::ceil(L.scale * (hi.x() - lo.x())));
  const int side_w = int(std::ceil(L.scale * (hi.y() - lo.y())));
  L.front_left = kMargin;
  L.side_left = kMargin + front_w + kGap;
  L.bottom = kTitle + height_px;
  const int width = L.side_left + side_w + kMargin, height = L.bottom + kLegend;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(250, 250, 250));

  auto pt = [&](const Vec3& p, int view) {
    const Eigen::Vector2d q = L.Project(p, view);
    return cv::Point(int(std::lround(q.x() * 16)), int(std::lround(q.y() * 16)));  // 4 fractional bits
  };
  for (int view = 0; view < 2; ++view) {
    const int left = view == 0 ? L.front_left : L.side_left, w = view == 0 ? front_w : side_w;
    // A winter sky fading toward the horizon, and the soil.
    const int ground = int(L.bottom - L.scale * (0.0 - L.z0));
    for (int v = kTitle; v < ground; ++v) {
      const double u = double(v - kTitle) / std::max(1, ground - kTitle);
      cv::line(img, {left, v}, {left + w, v}, cv::Scalar(238 - 10 * u, 228 - 4 * u, 214 + 14 * u));
    }
    cv::rectangle(img, {left, ground}, {left + w, L.bottom}, cv::Scalar(95, 115, 140), cv::FILLED);
    cv::rectangle(img, {left, kTitle}, {left + w, L.bottom}, cv::Scalar(120, 120, 120), 1);
  }

  // Items, per view, drawn far to near.
  std::vector<Item> items[2];
  auto add_segment = [&](const Vec3& a, const Vec3& b, double r, const std::array<uint8_t, 3>& c) {
    items[0].push_back({0.5 * (a.y() + b.y()), 0, a, b, r, c});
    items[1].push_back({0.5 * (a.x() + b.x()), 0, a, b, r, c});
  };
  auto add_disc = [&](const Vec3& p, double r, const std::array<uint8_t, 3>& c) {
    items[0].push_back({p.y(), 1, p, p, r, c});
    items[1].push_back({p.x(), 1, p, p, r, c});
  };
  auto pale = [](std::array<uint8_t, 3> c) {
    for (auto& v : c) v = uint8_t(0.45 * v + 0.55 * 246);
    return c;
  };
  if (plant.trellis) {
    const Trellis& t = *plant.trellis;
    const auto post = ClassColor(SemanticClass::kPost);
    // Posts stand in front of the vine in the side view: drawn behind it there.
    for (double x : posts) {
      const Vec3 a(x, 0, 0), b(x, 0, t.post_height);
      items[0].push_back({0.0, 0, a, b, 0.5 * t.post_diameter, post});
      items[1].push_back({-1e9, 0, a, b, 0.5 * t.post_diameter, pale(post)});
    }
    if (t.pot_diameter > 0 && !plant.organs.empty() && !plant.organs.front().skeleton.empty()) {
      // Under the trunk, its front face hiding the trunk's foot.
      const Vec3 foot = plant.organs.front().skeleton.front().head<3>();
      const Vec3 a(foot.x(), foot.y(), 0.0), b(foot.x(), foot.y(), t.pot_height);
      const double rp = 0.5 * t.pot_diameter;
      const auto pot = ClassColor(SemanticClass::kPot);
      items[0].push_back({foot.y() + rp, 2, a, b, rp, pot});
      items[1].push_back({foot.x() + rp, 2, a, b, rp, pot});
    }
    // Wires run along the row: lines in the front view, dots in the side view.
    const auto wire = ClassColor(SemanticClass::kWire);
    for (const Wire& w : t.wires) {
      items[0].push_back({w.y, 0, Vec3(lo.x(), w.y, w.z), Vec3(hi.x(), w.y, w.z), 0.5 * w.diameter, wire});
      items[1].push_back({1e9,
                          1,
                          Vec3(0, w.y, w.z),
                          Vec3(0, w.y, w.z),
                          std::max(0.5 * w.diameter, 4.0 / L.scale),
                          {110, 110, 120}});
    }
  }
  if (plant.pot) {
    // The plant's own pot, its front face hiding the stem's foot in the soil.
    const Pot& p = *plant.pot;
    const Vec3 a = p.base, b = p.base + Vec3(0, 0, p.height);
    const double rp = 0.5 * p.top_diameter;
    const auto pot = ClassColor(SemanticClass::kPot);
    items[0].push_back({p.base.y() + rp, 2, a, b, rp, pot});
    items[1].push_back({p.base.x() + rp, 2, a, b, rp, pot});
  }
  // What the cuts remove is drawn pale, so the picture shows the pruned plant.
  std::vector<double> cut_from(plant.organs.size(), std::numeric_limits<double>::infinity());
  for (const agronomy::Cut& cut : plant.cuts)
    if (cut.organ >= 0 && size_t(cut.organ) < cut_from.size())
      cut_from[size_t(cut.organ)] = std::min(cut_from[size_t(cut.organ)], cut.s);
  // Parents come before their children in a grown plant.
  std::vector<char> gone(plant.organs.size(), 0);
  for (const Organ& o : plant.organs)
    if (o.parent >= 0 && o.parent < o.id)
      gone[size_t(o.id)] = gone[size_t(o.parent)] || o.attach_s > cut_from[size_t(o.parent)];
  // When every leaf goes (the full deleafing truth), paling them all would
  // only wash the picture out: the cut marks say it.
  size_t petioles = 0, petiole_cuts = 0;
  for (const Organ& o : plant.organs) petioles += o.cls == SemanticClass::kPetiole;
  for (const agronomy::Cut& cut : plant.cuts) petiole_cuts += cut.type == agronomy::CutType::kPetiole;
  if (petioles > 0 && petiole_cuts == petioles) std::fill(gone.begin(), gone.end(), 0);
  for (const Organ& o : plant.organs) {
    const bool removed = gone[size_t(o.id)];
    if (!o.skeleton.empty()) {
      const auto c = WoodColor(o);
      double s = 0;
      for (size_t i = 0; i + 1 < o.skeleton.size(); ++i) {
        const Vec3 a = o.skeleton[i].head<3>(), b = o.skeleton[i + 1].head<3>();
        const bool cut_off =
            removed || (s + 0.5 * (b - a).norm() > cut_from[size_t(o.id)] && !(petioles > 0 && petiole_cuts == petioles));
        add_segment(a, b, 0.5 * (o.skeleton[i][3] + o.skeleton[i + 1][3]), cut_off ? pale(c) : c);
        s += (b - a).norm();
      }
      if (o.wound) add_disc(o.skeleton.back().head<3>(), 0.8 * o.skeleton.back()[3], {225, 205, 160});
    } else if (!o.mesh.empty()) {
      // Leaves and fruit: their triangles, shaded by how squarely each faces the viewer.
      const auto base = removed ? pale(ClassColor(o.cls)) : ClassColor(o.cls);
      for (const auto& t : o.mesh.triangles) {
        const Vec3 &a = o.mesh.vertices[size_t(t[0])], &b = o.mesh.vertices[size_t(t[1])],
                   &c = o.mesh.vertices[size_t(t[2])];
        const Vec3 n = (b - a).cross(c - a).normalized();
        const Vec3 centre = (a + b + c) / 3.0;
        for (int view = 0; view < 2; ++view) {
          const double facing = std::abs(view == 0 ? n.y() : n.x());
          auto color = base;
          for (auto& v : color) v = uint8_t(std::lround(v * (0.7 + 0.3 * facing)));
          items[view].push_back({view == 0 ? centre.y() : centre.x(), 3, a, b, 0.0, color, c});
        }
      }
    } else if (o.cls != SemanticClass::kNode && o.radius > 0) {
      // Other point organs (pepper flower buds).
      add_disc(o.position, o.radius, removed ? pale(ClassColor(o.cls)) : ClassColor(o.cls));
    } else if (o.cls == SemanticClass::kNode && o.radius > 0) {
      const bool cut_off = removed || (o.parent >= 0 && o.attach_s > cut_from[size_t(o.parent)]);
      const auto c = cut_off ? pale(ClassColor(SemanticClass::kNode)) : ClassColor(SemanticClass::kNode);
      const Vec3 dir = o.bud_direction.norm() > 1e-9 ? Vec3(o.bud_direction.normalized()) : Vec3::Zero();
      if (o.basal) {
        add_disc(o.position + kBasalBudOffsetScale * o.radius * dir, o.radius, c);
      } else {
        add_disc(o.position, o.radius, c);
        add_disc(o.position + kBudOffsetScale * o.radius * dir, kBudRadiusScale * o.radius,
                 {uint8_t(0.7 * c[0]), uint8_t(0.7 * c[1]), uint8_t(0.7 * c[2])});
      }
    }
  }
  for (int view = 0; view < 2; ++view) {
    auto& list = items[view];
    std::stable_sort(list.begin(), list.end(),
                     [](const Item& a, const Item& b) { return a.depth < b.depth; });
    for (const Item& it : list) {
      const int thick = std::max(1, int(std::lround(2 * it.radius * L.scale)));
      if (it.kind == 0) {
        cv::line(img, pt(it.a, view), pt(it.b, view), Bgr(it.color), thick, cv::LINE_AA, 4);
      } else if (it.kind == 3) {
        const cv::Point tri[3] = {pt(it.a, view), pt(it.b, view), pt(it.c, view)};
        cv::fillConvexPoly(img, tri, 3, Bgr(it.color), cv::LINE_AA, 4);
      } else if (it.kind == 2) {
        const Eigen::Vector2d lo2 = L.Project(it.a, view), hi2 = L.Project(it.b, view);
        const double half = it.radius * L.scale;
        cv::rectangle(img, cv::Point(int(lo2.x() - half), int(hi2.y())),
                      cv::Point(int(lo2.x() + half), int(lo2.y())), Bgr(it.color), cv::FILLED, cv::LINE_AA);
      } else {
        cv::circle(img, pt(it.a, view), std::max(16, int(std::lround(it.radius * L.scale * 16))),
                   Bgr(it.color), cv::FILLED, cv::LINE_AA, 4);
      }
    }
  }

  // Cuts: a bar across the branch and a ring, coloured by type.
  std::set<agronomy::CutType> types;
  for (const agronomy::Cut& cut : plant.cuts) {
    types.insert(cut.type);
    for (int view = 0; view < 2; ++view) {
      const Eigen::Vector2d c = L.Project(cut.position, view);
      const Eigen::Vector2d t = L.Project(cut.position + 0.01 * cut.axis, view) - c;
      const double half = std::max(7.0, 1.8 * cut.diameter * L.scale);
      const cv::Scalar color = Bgr(CutColor(cut.type));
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

  // Title and legend.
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
  // The title shrinks to fit narrow pictures.
  int baseline = 0;
  const double title_w = cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, 0.7, 2, &baseline).width;
  const double font = 0.7 * std::min(1.0, (width - 2 * kMargin) / title_w);
  cv::putText(img, title, {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(30, 30, 30),
              font < 0.5 ? 1 : 2, cv::LINE_AA);
  cv::putText(img, "front (from +y)", {L.front_left + 6, kTitle + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::putText(img, "side (from +x)", {L.side_left + 6, kTitle + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  std::set<SemanticClass> classes;
  for (const Organ& o : plant.organs) classes.insert(o.cls);
  if (plant.trellis) classes.insert(SemanticClass::kWire);
  int x = kMargin;
  const int row1 = L.bottom + 24, row2 = L.bottom + 50;
  for (SemanticClass c : classes) {
    cv::rectangle(img, {x, row1 - 11}, {x + 14, row1 + 3}, Bgr(ClassColor(c)), cv::FILLED);
    cv::putText(img, std::string(ClassName(c)), {x + 19, row1}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    x += 28 + 10 * int(ClassName(c).size());
  }
  x = kMargin;
  if (!plant.cuts.empty() && !(petioles > 0 && petiole_cuts == petioles)) {
    cv::putText(img, "pale: removed by the cuts", {x, row2}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    x += 240;
  }
  for (agronomy::CutType t : types) {
    cv::line(img, {x, row2 - 4}, {x + 14, row2 - 4}, Bgr(CutColor(t)), 3, cv::LINE_AA);
    const std::string name = "cut: " + std::string(agronomy::CutTypeName(t));
    cv::putText(img, name, {x + 19, row2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(40, 40, 40), 1,
                cv::LINE_AA);
    x += 28 + 10 * int(name.size());
  }

  RgbImage out(img.cols, img.rows);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(v, u);
      out.at(u, v) = {p[2], p[1], p[0]};
    }
  if (layout_out) *layout_out = L;
  return out;
}

void WritePreviewPng(const std::filesystem::path& path, const PlantModel& plant) {
  const RgbImage rgb = RenderPreview(plant);
  cv::Mat img(rgb.height, rgb.width, CV_8UC3);
  for (int v = 0; v < rgb.height; ++v)
    for (int u = 0; u < rgb.width; ++u) {
      const Rgb8& p = rgb.at(u, v);
      img.at<cv::Vec3b>(v, u) = {p.b, p.g, p.r};
    }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw InputError(path.string() + ": cannot encode the preview PNG");
  WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace pb::plants
