#include "eval/trajectory_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/plot_layout.h"
#include "plants/plant_sketch.h"

namespace pb::eval {
namespace {

constexpr int kMaxFrusta = 40;        // more would hide the path under them
constexpr int kMaxWidthPx = 1600;
constexpr int kMaxPanelsHeightPx = 1300;
constexpr int kTitlePx = 76;
constexpr int kGapPx = 30;
constexpr int kMaxLinePx = 12;  // thicker organs would hide the path

// The front panel (x right, z up) above the top panel (x right, y up).
struct Layout {
  PlotPanel front, top;
  cv::Point2f Project(const Vec3& p, int view) const {
    const Eigen::Vector2d q = (view == 0 ? front : top).Project(p);
    return {float(q.x()), float(q.y())};
  }
};

// Blue at the start of the path, red at its end (RGB).
cv::Scalar TimeColour(double f) { return cv::Scalar(220 * f, 40, 220 * (1 - f)); }

// The plant's organs in class colours faded by `fade`, in both panels.
void DrawPlant(RgbImage& image, const Layout& L, const plants::PlantModel& plant, double fade) {
  std::vector<plants::SketchItem> items[2];
  plants::AddOrganItems(plant, plants::OrganStyle{.show_pruning = false, .fade = fade}, items);
  plants::DrawSketchItems(image, L.front, items[0], kMaxLinePx);
  plants::DrawSketchItems(image, L.top, items[1], kMaxLinePx);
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
  PlotBounds bounds;
  for (const auto& o : target.organs) {
    if (o.skeleton.empty()) bounds.Extend(o.position);
    for (const auto& q : o.skeleton) bounds.Extend(q.head<3>());
    for (const Vec3& v : o.mesh.vertices) bounds.Extend(v);
  }
  for (const Vec3& t : targets) bounds.Extend(t);
  for (const auto& p : poses) bounds.Extend(p.X_WC.translation());
  if (bounds.Empty()) throw InternalError("trajectory preview: nothing to draw");
  bounds.Pad(0.08);
  const Vec3 lo = bounds.lo, hi = bounds.hi, size = bounds.Size();

  Layout L;
  const double scale = std::min(kMaxWidthPx / size.x(), (kMaxPanelsHeightPx - kGapPx) / (size.y() + size.z()));
  const int front_top = kTitlePx, top_top = kTitlePx + int(std::ceil(size.z() * scale)) + kGapPx;
  L.front = PlotPanel{.h_axis = 0, .v_axis = 2, .scale = scale, .h0 = lo.x(), .v0 = hi.z(), .left = 0.0,
                      .row0 = double(front_top)};
  L.top = PlotPanel{.h_axis = 0, .v_axis = 1, .scale = scale, .h0 = lo.x(), .v0 = hi.y(), .left = 0.0,
                    .row0 = double(top_top)};
  const int width = std::max(820, int(std::ceil(size.x() * scale)));
  const int height = top_top + int(std::ceil(size.y() * scale)) + 4;
  RgbImage image(width, height, Rgb8{252, 252, 252});
  cv::Mat img(height, width, CV_8UC3, image.data.data());  // drawn in RGB order

  // Panel backgrounds, the ground line and the panel names.
  const int front_bottom = front_top + int(std::ceil(size.z() * scale));
  cv::rectangle(img, cv::Point(0, front_top), cv::Point(width - 1, front_bottom),
                cv::Scalar(235, 240, 245), cv::FILLED);
  cv::rectangle(img, cv::Point(0, top_top), cv::Point(width - 1, height - 5),
                cv::Scalar(238, 245, 238), cv::FILLED);
  if (lo.z() < 0.0 && hi.z() > 0.0) {
    const int g = int(L.Project(Vec3(0, 0, 0), 0).y);
    cv::line(img, cv::Point(0, g), cv::Point(width - 1, g), cv::Scalar(170, 150, 120), 1);
  }
  auto label = [&](const std::string& text, cv::Point at, double size_pt = 0.5) {
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size_pt, cv::Scalar(30, 30, 30), 1,
                cv::LINE_AA);
  };
  label("front view (x right, z up; seen from the robot side +y)", cv::Point(8, front_top + 18));
  label("top view (x right, y up; the robot side +y is up)", cv::Point(8, top_top + 18));

  // The trellis wires run along the row (x) across the whole picture.
  if (target.trellis)
    for (const auto& wire : target.trellis->wires) {
      const cv::Scalar grey(150, 150, 150);
      const int fy = int(L.Project(Vec3(0, wire.y, wire.z), 0).y);
      const int ty = int(L.Project(Vec3(0, wire.y, wire.z), 1).y);
      cv::line(img, cv::Point(0, fy), cv::Point(width - 1, fy), grey, 1, cv::LINE_AA);
      cv::line(img, cv::Point(0, ty), cv::Point(width - 1, ty), grey, 1, cv::LINE_AA);
    }
  for (const auto& n : neighbours) DrawPlant(image, L, n, 0.7);
  DrawPlant(image, L, target, 0.0);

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
                n ? poses.front().t : 0.0, n ? poses.back().t : 0.0, scale);
  label(title, cv::Point(8, 22), 0.6);
  label(info, cv::Point(8, 44), 0.45);
  label("path: blue (start, circled) -> red (end), frusta on it; crosses: targets; grey: wires",
        cv::Point(8, 64), 0.45);

  WritePng(path, image);
}

}  // namespace pb::eval
