#include "eval/figures.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/plot_layout.h"
#include "eval/matching.h"

namespace pb::eval {

namespace {

// A front view (x right, z up, seen from the robot side) fitted to the
// plant and `extra` points, drawn with OpenCV into an RGB image.
struct FrontCanvas {
  RgbImage image;
  cv::Mat img;
  PlotPanel front;
  double px_per_m = 0.0;
  int w = 0, h = 0;

  // False when there is nothing to draw.
  bool Fit(const plants::PlantModel& truth, const std::vector<Vec3>& extra) {
    PlotBounds bounds;
    for (const auto& o : truth.organs)
      for (const auto& q : o.skeleton) bounds.Extend(q.head<3>());
    for (const Vec3& p : extra) bounds.Extend(p);
    if (bounds.Empty()) return false;
    bounds.Pad(0.03);
    const Vec3 size = bounds.Size();
    px_per_m = std::min(1000.0, 1400.0 / std::max(size.x(), size.z()));
    w = int(size.x() * px_per_m) + 1;
    h = int(size.z() * px_per_m) + 1;
    front = PlotPanel{.h_axis = 0, .v_axis = 2, .scale = px_per_m, .h0 = bounds.lo.x(), .v0 = bounds.hi.z()};
    image = RgbImage(w, h, Rgb8{250, 250, 250});
    img = cv::Mat(h, w, CV_8UC3, image.data.data());  // drawn in RGB order
    return true;
  }
  cv::Point Px(const Vec3& p) const {
    const Eigen::Vector2d q = front.Project(p);
    return cv::Point(int(q.x()), int(q.y()));
  }
  void Legend(const std::string& text, int row) {
    cv::putText(img, text, cv::Point(8, 20 + 18 * row), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(20, 20, 20), 1,
                cv::LINE_AA);
  }
};

// RGB colour of a reachability verdict.
cv::Scalar VerdictColour(const sim::CutReach& r) {
  if (r.reachable) return cv::Scalar(40, 160, 40);
  if (r.reason == sim::kReasonBladeTooSmall) return cv::Scalar(230, 140, 20);
  if (r.reason == sim::kReasonOutOfReach) return cv::Scalar(220, 30, 30);
  if (r.reason == sim::kReasonJointLimits) return cv::Scalar(150, 40, 180);
  if (r.reason == sim::kReasonApproachBlocked) return cv::Scalar(120, 80, 40);
  return cv::Scalar(30, 90, 220);  // collision_<class>
}

}  // namespace

void WriteEpisodeFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                        const SemanticCloud& cloud, const std::vector<agronomy::Cut>& pred,
                        double gate) {
  std::vector<Vec3> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.push_back(p.p.cast<double>());
  FrontCanvas canvas;
  if (!canvas.Fit(truth, points)) return;
  RgbImage& image = canvas.image;
  cv::Mat& img = canvas.img;
  const int w = canvas.w, h = canvas.h;
  const double px_per_m = canvas.px_per_m;
  auto to_px = [&](const Vec3& p) { return canvas.Px(p); };
  // Points, far to near, so nearer surfaces stay on top.
  std::vector<size_t> order(cloud.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cloud[a].p.y() < cloud[b].p.y(); });
  for (size_t i : order) {
    const auto& p = cloud[i];
    const auto c = ClassColor(FromId(p.cls));
    const cv::Point q = to_px(p.p.cast<double>());
    if (q.x >= 0 && q.y >= 0 && q.x < w && q.y < h) image.at(q.x, q.y) = Rgb8{c[0], c[1], c[2]};
  }
  const CutMatching m = MatchCuts(truth.cuts, pred, gate);
  std::vector<char> matched(truth.cuts.size(), false);
  for (const auto& x : m.matches) matched[x.truth] = true;
  const int r = std::max(3, int(gate * px_per_m));
  for (size_t i = 0; i < truth.cuts.size(); ++i) {
    const cv::Scalar col = matched[i] ? cv::Scalar(40, 160, 40) : cv::Scalar(220, 30, 30);
    cv::circle(img, to_px(truth.cuts[i].position), r, col, 2, cv::LINE_AA);
  }
  for (const auto& c : pred)
    cv::drawMarker(img, to_px(c.position), cv::Scalar(160, 40, 160), cv::MARKER_CROSS, 2 * r, 2, cv::LINE_AA);
  canvas.Legend("front view; circles: true cuts (green matched, red missed); crosses: proposed", 0);
  WritePng(path, image);
}

void WriteReachFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                      const std::vector<agronomy::Cut>& pred, const std::vector<sim::CutReach>& truth_reach,
                      const std::vector<sim::CutReach>& pred_reach) {
  PB_CHECK(truth_reach.size() == truth.cuts.size() && pred_reach.size() == pred.size(),
           "one reachability result per cut");
  std::vector<Vec3> points;
  for (const auto& c : pred) points.push_back(c.position);
  FrontCanvas canvas;
  if (!canvas.Fit(truth, points)) return;
  // The plant's skeleton in grey, thicker for thicker wood.
  for (const auto& o : truth.organs)
    for (size_t k = 0; k + 1 < o.skeleton.size(); ++k)
      cv::line(canvas.img, canvas.Px(o.skeleton[k].head<3>()), canvas.Px(o.skeleton[k + 1].head<3>()),
               cv::Scalar(150, 150, 150), std::max(1, int(2 * o.skeleton[k].w() * canvas.px_per_m)), cv::LINE_AA);
  const int r = std::max(4, int(0.008 * canvas.px_per_m));
  for (size_t i = 0; i < truth.cuts.size(); ++i)
    cv::circle(canvas.img, canvas.Px(truth.cuts[i].position), r, VerdictColour(truth_reach[i]), 2, cv::LINE_AA);
  for (size_t i = 0; i < pred.size(); ++i)
    cv::drawMarker(canvas.img, canvas.Px(pred[i].position), VerdictColour(pred_reach[i]), cv::MARKER_CROSS, 2 * r,
                   2, cv::LINE_AA);
  canvas.Legend("front view; circles: true cuts, crosses: proposed; green reachable, red out_of_reach,", 0);
  canvas.Legend("purple joint_limits, blue collision_<class>, brown approach_blocked, orange blade_too_small", 1);
  WritePng(path, canvas.image);
}

}  // namespace pb::eval
