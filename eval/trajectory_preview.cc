#include "eval/trajectory_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/classes.h"
#include "core/error.h"
#include "core/file_io.h"

namespace pb::eval {
namespace {

constexpr int kMaxFrusta = 40;        // more would hide the path under them
constexpr int kMaxWidthPx = 1600;
constexpr int kMaxPanelsHeightPx = 1300;
constexpr int kTitlePx = 76;
constexpr int kGapPx = 30;

struct Layout {
  double scale = 1.0;  // px per m
  double x0 = 0, y1 = 0, z1 = 0;  // world values at the panels' left and top edges
  int front_top = 0, top_top = 0;
  // view 0: front (x right, z up); view 1: top (x right, y up).
  cv::Point2f Project(const Vec3& p, int view) const {
    const float u = float((p.x() - x0) * scale);
    if (view == 0) return {u, float(front_top + (z1 - p.z()) * scale)};
    return {u, float(top_top + (y1 - p.y()) * scale)};
  }
};

cv::Scalar Bgr(const std::array<uint8_t, 3>& c, double fade = 0.0) {
  auto f = [&](uint8_t v) { return v + fade * (255 - v); };
  return cv::Scalar(f(c[2]), f(c[1]), f(c[0]));
}

// Blue at the start of the path, red at its end.
cv::Scalar TimeColour(double f) { return cv::Scalar(220 * (1 - f), 40, 220 * f); }

void DrawPlant(cv::Mat& img, const Layout& L, const plants::PlantModel& plant, double fade) {
  for (int view = 0; view < 2; ++view) {
    for (const auto& organ : plant.organs) {
      const cv::Scalar colour = Bgr(ClassColor(organ.cls), fade);
      if (!organ.mesh.empty()) {  // leaf blades and fruit
        for (const auto& t : organ.mesh.triangles) {
          cv::Point tri[3];
          for (int k = 0; k < 3; ++k) {
            const cv::Point2f q = L.Project(organ.mesh.vertices[size_t(t[k])], view);
            tri[k] = cv::Point(int(std::lround(q.x * 16)), int(std::lround(q.y * 16)));
          }
          cv::fillConvexPoly(img, tri, 3, colour, cv::LINE_AA, 4);
        }
        continue;
      }
      if (organ.skeleton.empty()) {
        const int r = std::max(1, int(std::lround(organ.radius * L.scale)));
        cv::circle(img, L.Project(organ.position, view), r, colour, cv::FILLED, cv::LINE_AA);
        continue;
      }
      for (size_t i = 1; i < organ.skeleton.size(); ++i) {
        const auto& a = organ.skeleton[i - 1];
        const auto& b = organ.skeleton[i];
        const int w = std::clamp(int(std::lround((a[3] + b[3]) * L.scale)), 1, 12);
        cv::line(img, L.Project(a.head<3>(), view), L.Project(b.head<3>(), view), colour, w,
                 cv::LINE_AA);
      }
    }
  }
}

// The image rectangle at `depth` in front of the camera, and its apex.
void DrawFrustum(cv::Mat& img, const Layout& L, const Pose& X_WC, const CameraIntrinsics& k,
                 double depth, const cv::Scalar& colour) {
  const double us[4] = {0, double(k.width - 1), double(k.width - 1), 0};
  const double vs[4] = {0, 0, double(k.height - 1), double(k.height - 1)};
  Vec3 corner[4];
  for (int i = 0; i < 4; ++i) corner[i] = X_WC * (depth * k.Ray(us[i], vs[i]));
  for (int view = 0; view < 2; ++view) {
    const cv::Point2f eye = L.Project(X_WC.translation(), view);
    for (int i = 0; i < 4; ++i) {
      cv::line(img, eye, L.Project(corner[i], view), colour, 1, cv::LINE_AA);
      cv::line(img, L.Project(corner[i], view), L.Project(corner[(i + 1) % 4], view), colour, 1,
               cv::LINE_AA);
    }
  }
}

}  // namespace

void WriteTrajectoryPreview(const std::filesystem::path& path, const std::string& title,
                            const plants::PlantModel& target, const sim::Neighbours& neighbours,
                            const std::vector<Vec3>& targets,
                            const std::vector<sim::TimedPose>& poses, const CameraIntrinsics& camera) {
  // Bounds: the target plant, the targets and the whole path (neighbours are
  // drawn where they fall inside).
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  auto grow = [&](const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& o : target.organs) {
    if (o.skeleton.empty()) grow(o.position);
    for (const auto& q : o.skeleton) grow(q.head<3>());
    for (const Vec3& v : o.mesh.vertices) grow(v);
  }
  for (const Vec3& t : targets) grow(t);
  for (const auto& p : poses) grow(p.X_WC.translation());
  if (!(hi.x() >= lo.x())) throw InternalError("trajectory preview: nothing to draw");
  const double margin = 0.08;
  lo -= Vec3::Constant(margin);
  hi += Vec3::Constant(margin);

  Layout L;
  const Vec3 size = hi - lo;
  L.scale = std::min(kMaxWidthPx / size.x(), (kMaxPanelsHeightPx - kGapPx) / (size.y() + size.z()));
  L.x0 = lo.x();
  L.y1 = hi.y();
  L.z1 = hi.z();
  L.front_top = kTitlePx;
  L.top_top = kTitlePx + int(std::ceil(size.z() * L.scale)) + kGapPx;
  const int width = std::max(820, int(std::ceil(size.x() * L.scale)));
  const int height = L.top_top + int(std::ceil(size.y() * L.scale)) + 4;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(252, 252, 252));

  // Panel backgrounds, the ground line and the panel names.
  const int front_bottom = L.front_top + int(std::ceil(size.z() * L.scale));
  cv::rectangle(img, cv::Point(0, L.front_top), cv::Point(width - 1, front_bottom),
                cv::Scalar(245, 240, 235), cv::FILLED);
  cv::rectangle(img, cv::Point(0, L.top_top), cv::Point(width - 1, height - 5),
                cv::Scalar(238, 245, 238), cv::FILLED);
  if (lo.z() < 0.0 && hi.z() > 0.0) {
    const int g = int(L.Project(Vec3(0, 0, 0), 0).y);
    cv::line(img, cv::Point(0, g), cv::Point(width - 1, g), cv::Scalar(120, 150, 170), 1);
  }
  auto label = [&](const std::string& text, cv::Point at, double size_pt = 0.5) {
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size_pt, cv::Scalar(30, 30, 30), 1,
                cv::LINE_AA);
  };
  label("front view (x right, z up; seen from the robot side +y)", cv::Point(8, L.front_top + 18));
  label("top view (x right, y up; the robot side +y is up)", cv::Point(8, L.top_top + 18));

  // The trellis wires run along the row (x) across the whole picture.
  if (target.trellis)
    for (const auto& wire : target.trellis->wires) {
      const cv::Scalar grey(150, 150, 150);
      const int fy = int(L.Project(Vec3(0, wire.y, wire.z), 0).y);
      const int ty = int(L.Project(Vec3(0, wire.y, wire.z), 1).y);
      cv::line(img, cv::Point(0, fy), cv::Point(width - 1, fy), grey, 1, cv::LINE_AA);
      cv::line(img, cv::Point(0, ty), cv::Point(width - 1, ty), grey, 1, cv::LINE_AA);
    }
  for (const auto& n : neighbours) DrawPlant(img, L, n, 0.7);
  DrawPlant(img, L, target, 0.0);

  // The path, coloured by time; frusta on a subset of the frames.
  const size_t n = poses.size();
  const double frustum_depth = 0.06;
  const size_t every = std::max<size_t>(1, (n + kMaxFrusta - 1) / kMaxFrusta);
  for (size_t k = 0; k < n; ++k) {
    const double f = n > 1 ? double(k) / double(n - 1) : 0.0;
    const cv::Scalar c = TimeColour(f);
    for (int view = 0; view < 2; ++view) {
      const cv::Point2f p = L.Project(poses[k].X_WC.translation(), view);
      if (k > 0)
        cv::line(img, L.Project(poses[k - 1].X_WC.translation(), view), p, c, 1, cv::LINE_AA);
      cv::circle(img, p, 2, c, cv::FILLED, cv::LINE_AA);
    }
    if (k % every == 0 || k + 1 == n) DrawFrustum(img, L, poses[k].X_WC, camera, frustum_depth, c);
  }
  if (n > 0)
    for (int view = 0; view < 2; ++view)
      cv::circle(img, L.Project(poses.front().X_WC.translation(), view), 7, TimeColour(0), 2,
                 cv::LINE_AA);
  for (const Vec3& t : targets)
    for (int view = 0; view < 2; ++view)
      cv::drawMarker(img, L.Project(t, view), cv::Scalar(160, 30, 160), cv::MARKER_CROSS, 12, 2,
                     cv::LINE_AA);

  char info[128];
  std::snprintf(info, sizeof(info), "%zu frames, t = %.2f .. %.2f s; 1 m = %.0f px", n,
                n ? poses.front().t : 0.0, n ? poses.back().t : 0.0, L.scale);
  label(title, cv::Point(8, 22), 0.6);
  label(info, cv::Point(8, 44), 0.45);
  label("path: blue (start, circled) -> red (end), frusta on it; crosses: targets; grey: wires",
        cv::Point(8, 64), 0.45);

  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw InputError(path.string() + ": cannot encode PNG");
  WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace pb::eval
