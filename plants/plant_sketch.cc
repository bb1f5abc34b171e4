// Organs to sketch items, and sketch items to antialiased pixels.
#include "plants/plant_sketch.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/classes.h"
#include "core/error.h"

namespace pb::plants {
namespace {

SketchColour Of(const std::array<uint8_t, 3>& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

SketchColour Faded(const std::array<uint8_t, 3>& c, double fade) {
  auto f = [&](uint8_t v) { return v + fade * (255 - v); };
  return {f(c[0]), f(c[1]), f(c[2])};
}

// Dead wood is grey-brown whatever its class.
std::array<uint8_t, 3> WoodColor(const Organ& o) {
  const auto c = ClassColor(o.cls);
  if (!o.dry) return c;
  return {uint8_t(0.35 * c[0] + 0.65 * 130), uint8_t(0.35 * c[1] + 0.65 * 120),
          uint8_t(0.35 * c[2] + 0.65 * 110)};
}

// What the cuts remove: per organ the arc length from which it is cut off
// (infinity where it is not cut), and whether all of it goes.
struct Removal {
  std::vector<double> cut_from;
  std::vector<char> gone;
  bool every_petiole = false;
};

Removal RemovalOf(const PlantModel& plant) {
  Removal r;
  r.cut_from.assign(plant.organs.size(), std::numeric_limits<double>::infinity());
  for (const agronomy::Cut& cut : plant.cuts)
    if (cut.organ >= 0 && size_t(cut.organ) < r.cut_from.size())
      r.cut_from[size_t(cut.organ)] = std::min(r.cut_from[size_t(cut.organ)], cut.s);
  // Parents come before their children in a grown plant.
  r.gone.assign(plant.organs.size(), 0);
  for (const Organ& o : plant.organs)
    if (o.parent >= 0 && o.parent < o.id)
      r.gone[size_t(o.id)] = r.gone[size_t(o.parent)] || o.attach_s > r.cut_from[size_t(o.parent)];
  r.every_petiole = EveryPetioleCut(plant);
  if (r.every_petiole) std::fill(r.gone.begin(), r.gone.end(), 0);
  return r;
}

void AddSegment(std::vector<SketchItem> items[2], const Vec3& a, const Vec3& b, double r, const SketchColour& c) {
  items[0].push_back({0.5 * (a.y() + b.y()), SketchItem::Kind::kSegment, a, b, r, c});
  items[1].push_back({0.5 * (a.x() + b.x()), SketchItem::Kind::kSegment, a, b, r, c});
}

void AddDisc(std::vector<SketchItem> items[2], const Vec3& p, double r, const SketchColour& c) {
  items[0].push_back({p.y(), SketchItem::Kind::kDisc, p, p, r, c});
  items[1].push_back({p.x(), SketchItem::Kind::kDisc, p, p, r, c});
}

// An organ as the preview of the pruning shows it.
void AddPrunedOrgan(const Organ& o, const Removal& removal, std::vector<SketchItem> items[2]) {
  const bool removed = removal.gone[size_t(o.id)];
  const auto pale_if = [](bool pale, const std::array<uint8_t, 3>& c) { return pale ? Pale(c) : c; };
  if (!o.skeleton.empty()) {
    const auto c = WoodColor(o);
    double s = 0;
    for (size_t i = 0; i + 1 < o.skeleton.size(); ++i) {
      const Vec3 a = o.skeleton[i].head<3>(), b = o.skeleton[i + 1].head<3>();
      const bool cut_off =
          removed || (s + 0.5 * (b - a).norm() > removal.cut_from[size_t(o.id)] && !removal.every_petiole);
      AddSegment(items, a, b, 0.5 * (o.skeleton[i][3] + o.skeleton[i + 1][3]), Of(pale_if(cut_off, c)));
      s += (b - a).norm();
    }
    if (o.wound) AddDisc(items, o.skeleton.back().head<3>(), 0.8 * o.skeleton.back()[3], {225, 205, 160});
  } else if (!o.mesh.empty()) {
    // Leaves and fruit: their triangles, shaded by how squarely each faces the viewer.
    const auto base = pale_if(removed, ClassColor(o.cls));
    for (const auto& t : o.mesh.triangles) {
      const Vec3 &a = o.mesh.vertices[size_t(t[0])], &b = o.mesh.vertices[size_t(t[1])],
                 &c = o.mesh.vertices[size_t(t[2])];
      const Vec3 n = (b - a).cross(c - a).normalized();
      const Vec3 centre = (a + b + c) / 3.0;
      for (int view = 0; view < 2; ++view) {
        const double facing = std::abs(view == 0 ? n.y() : n.x());
        auto colour = base;
        for (auto& v : colour) v = uint8_t(std::lround(v * (0.7 + 0.3 * facing)));
        items[view].push_back(
            {view == 0 ? centre.y() : centre.x(), SketchItem::Kind::kTriangle, a, b, 0.0, Of(colour), c});
      }
    }
  } else if (o.cls != SemanticClass::kNode && o.radius > 0) {
    // Other point organs (pepper flower buds).
    AddDisc(items, o.position, o.radius, Of(pale_if(removed, ClassColor(o.cls))));
  } else if (o.cls == SemanticClass::kNode && o.radius > 0) {
    const bool cut_off = removed || (o.parent >= 0 && o.attach_s > removal.cut_from[size_t(o.parent)]);
    const auto c = pale_if(cut_off, ClassColor(SemanticClass::kNode));
    const Vec3 dir = o.bud_direction.norm() > 1e-9 ? Vec3(o.bud_direction.normalized()) : Vec3::Zero();
    if (o.basal) {
      AddDisc(items, o.position + kBasalBudOffsetScale * o.radius * dir, o.radius, Of(c));
    } else {
      AddDisc(items, o.position, o.radius, Of(c));
      AddDisc(items, o.position + kBudOffsetScale * o.radius * dir, kBudRadiusScale * o.radius,
              {double(uint8_t(0.7 * c[0])), double(uint8_t(0.7 * c[1])), double(uint8_t(0.7 * c[2]))});
    }
  }
}

// An organ in its plain class colour.
void AddPlainOrgan(const Organ& o, double fade, std::vector<SketchItem> items[2]) {
  const SketchColour colour = Faded(ClassColor(o.cls), fade);
  if (!o.mesh.empty()) {  // leaf blades and fruit
    for (const auto& t : o.mesh.triangles) {
      const Vec3 &a = o.mesh.vertices[size_t(t[0])], &b = o.mesh.vertices[size_t(t[1])],
                 &c = o.mesh.vertices[size_t(t[2])];
      for (int view = 0; view < 2; ++view) items[view].push_back({0.0, SketchItem::Kind::kTriangle, a, b, 0.0, colour, c});
    }
    return;
  }
  if (o.skeleton.empty()) {
    AddDisc(items, o.position, o.radius, colour);
    return;
  }
  for (size_t i = 1; i < o.skeleton.size(); ++i) {
    AddSegment(items, o.skeleton[i - 1].head<3>(), o.skeleton[i].head<3>(),
               0.5 * (o.skeleton[i - 1][3] + o.skeleton[i][3]), colour);
  }
}

}  // namespace

std::array<uint8_t, 3> Pale(std::array<uint8_t, 3> colour) {
  for (auto& v : colour) v = uint8_t(0.45 * v + 0.55 * 246);
  return colour;
}

bool EveryPetioleCut(const PlantModel& plant) {
  size_t petioles = 0, petiole_cuts = 0;
  for (const Organ& o : plant.organs) petioles += o.cls == SemanticClass::kPetiole;
  for (const agronomy::Cut& cut : plant.cuts) petiole_cuts += cut.type == agronomy::CutType::kPetiole;
  return petioles > 0 && petiole_cuts == petioles;
}

void AddOrganItems(const PlantModel& plant, const OrganStyle& style, std::vector<SketchItem> items[2]) {
  if (!style.show_pruning) {
    for (const Organ& o : plant.organs) AddPlainOrgan(o, style.fade, items);
    return;
  }
  const Removal removal = RemovalOf(plant);
  for (const Organ& o : plant.organs) AddPrunedOrgan(o, removal, items);
}

void DrawSketchItems(RgbImage& image, const PlotPanel& panel, const std::vector<SketchItem>& items,
                     int max_width_px) {
  PB_CHECK(image.data.size() == size_t(image.width) * image.height, "image size");
  // Drawn in RGB order straight into our pixels: OpenCV treats the channels alike.
  cv::Mat img(image.height, image.width, CV_8UC3, image.data.data());
  auto pt = [&](const Vec3& p) {
    const Eigen::Vector2d q = panel.Project(p);
    return cv::Point(int(std::lround(q.x() * 16)), int(std::lround(q.y() * 16)));  // 4 fractional bits
  };
  for (const SketchItem& it : items) {
    const cv::Scalar colour(it.colour[0], it.colour[1], it.colour[2]);
    switch (it.kind) {
      case SketchItem::Kind::kSegment: {
        const int thick = std::clamp(int(std::lround(2 * it.radius * panel.scale)), 1, max_width_px);
        cv::line(img, pt(it.a), pt(it.b), colour, thick, cv::LINE_AA, 4);
        break;
      }
      case SketchItem::Kind::kTriangle: {
        const cv::Point tri[3] = {pt(it.a), pt(it.b), pt(it.c)};
        cv::fillConvexPoly(img, tri, 3, colour, cv::LINE_AA, 4);
        break;
      }
      case SketchItem::Kind::kBox: {
        const Eigen::Vector2d lo = panel.Project(it.a), hi = panel.Project(it.b);
        const double half = it.radius * panel.scale;
        cv::rectangle(img, cv::Point(int(lo.x() - half), int(hi.y())), cv::Point(int(lo.x() + half), int(lo.y())),
                      colour, cv::FILLED, cv::LINE_AA);
        break;
      }
      case SketchItem::Kind::kDisc:
        cv::circle(img, pt(it.a), std::max(16, int(std::lround(it.radius * panel.scale * 16))), colour,
                   cv::FILLED, cv::LINE_AA, 4);
        break;
    }
  }
}

}  // namespace pb::plants
