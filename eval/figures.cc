#include "eval/figures.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/matching.h"

namespace pb::eval {

void WriteEpisodeFigure(const std::filesystem::path& path, const plants::PlantModel& truth,
                        const SemanticCloud& cloud, const std::vector<agronomy::Cut>& pred,
                        double gate) {
  // Bounds of the plant in the x-z plane.
  double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9;
  auto grow = [&](double x, double z) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    z0 = std::min(z0, z);
    z1 = std::max(z1, z);
  };
  for (const auto& o : truth.organs)
    for (const auto& q : o.skeleton) grow(q.x(), q.z());
  for (const auto& p : cloud) grow(p.p.x(), p.p.z());
  if (x1 < x0) return;
  const double margin = 0.03;
  x0 -= margin, x1 += margin, z0 -= margin, z1 += margin;
  const double px_per_m = std::min(1000.0, 1400.0 / std::max(x1 - x0, z1 - z0));
  const int w = int((x1 - x0) * px_per_m) + 1, h = int((z1 - z0) * px_per_m) + 1;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(250, 250, 250));
  auto to_px = [&](double x, double z) {
    return cv::Point(int((x - x0) * px_per_m), int((z1 - z) * px_per_m));
  };
  // Points, far to near, so nearer surfaces stay on top.
  std::vector<size_t> order(cloud.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cloud[a].p.y() < cloud[b].p.y(); });
  for (size_t i : order) {
    const auto& p = cloud[i];
    const auto c = ClassColor(FromId(p.cls));
    const cv::Point q = to_px(p.p.x(), p.p.z());
    if (q.x >= 0 && q.y >= 0 && q.x < w && q.y < h) img.at<cv::Vec3b>(q) = cv::Vec3b(c[2], c[1], c[0]);
  }
  const CutMatching m = MatchCuts(truth.cuts, pred, gate);
  std::vector<char> matched(truth.cuts.size(), false);
  for (const auto& x : m.matches) matched[x.truth] = true;
  const int r = std::max(3, int(gate * px_per_m));
  for (size_t i = 0; i < truth.cuts.size(); ++i) {
    const auto& c = truth.cuts[i];
    const cv::Scalar col = matched[i] ? cv::Scalar(40, 160, 40) : cv::Scalar(30, 30, 220);
    cv::circle(img, to_px(c.position.x(), c.position.z()), r, col, 2, cv::LINE_AA);
  }
  for (const auto& c : pred)
    cv::drawMarker(img, to_px(c.position.x(), c.position.z()), cv::Scalar(160, 40, 160),
                   cv::MARKER_CROSS, 2 * r, 2, cv::LINE_AA);
  const std::string legend = "front view; circles: true cuts (green matched, red missed); crosses: proposed";
  cv::putText(img, legend, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(20, 20, 20), 1,
              cv::LINE_AA);
  const std::string tmp = path.string() + ".tmp.png";
  if (!cv::imwrite(tmp, img)) throw InputError(path.string() + ": cannot write PNG");
  std::filesystem::rename(tmp, path);
}

}  // namespace pb::eval
