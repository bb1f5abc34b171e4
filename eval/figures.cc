#include "eval/figures.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/plot_layout.h"
#include "eval/matching.h"

namespace pb::eval {

void WriteEpisodeFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                        const SemanticCloud& cloud, const std::vector<agronomy::Cut>& pred,
                        double gate) {
  // Bounds of the plant in the x-z plane.
  PlotBounds bounds;
  for (const auto& o : truth.organs)
    for (const auto& q : o.skeleton) bounds.Extend(q.head<3>());
  for (const auto& p : cloud) bounds.Extend(p.p.cast<double>());
  if (bounds.Empty()) return;
  bounds.Pad(0.03);
  const Vec3 size = bounds.Size();
  const double px_per_m = std::min(1000.0, 1400.0 / std::max(size.x(), size.z()));
  const int w = int(size.x() * px_per_m) + 1, h = int(size.z() * px_per_m) + 1;
  const PlotPanel front{.h_axis = 0, .v_axis = 2, .scale = px_per_m, .h0 = bounds.lo.x(), .v0 = bounds.hi.z()};
  RgbImage image(w, h, Rgb8{250, 250, 250});
  cv::Mat img(h, w, CV_8UC3, image.data.data());  // drawn in RGB order
  auto to_px = [&](const Vec3& p) {
    const Eigen::Vector2d q = front.Project(p);
    return cv::Point(int(q.x()), int(q.y()));
  };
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
  const std::string legend = "front view; circles: true cuts (green matched, red missed); crosses: proposed";
  cv::putText(img, legend, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(20, 20, 20), 1,
              cv::LINE_AA);
  WritePng(path, image);
}

}  // namespace pb::eval
