#include "sim/segmentation_noise.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <sstream>

#include "core/classes.h"
#include "core/error.h"
#include "sim/noise_field.h"

namespace pb::sim {
namespace {

constexpr uint16_t kFar = 0x7FFF;  // "no boundary"; small enough that kFar + 4 fits in uint16
constexpr int kMaxClasses = kNumClasses;  // class ids 1..14 can be scored
constexpr int kBlobGrid = 8;              // px between samples of the blob field

// Adds a class with IoU target `iou`, false positives `fp_per_fn` times the
// misses: IoU = r / (1 + q) with q = beta (1 - r) gives
// r = J (1 + beta) / (1 + beta J).
void AddClass(SegmentationParams& p, const char* name, double iou, double fp_per_fn = 1.0) {
  const double r = iou * (1 + fp_per_fn) / (1 + fp_per_fn * iou);
  p.classes.push_back(name);
  p.recall.push_back(r);
  p.false_positive_ratio.push_back(fp_per_fn * (1 - r));
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A world point for pixel i: its true surface, or a point at max_depth on
// its ray where the sensor range ends.
Vec3f WorldPoint(const RenderedFrame& truth, const CameraIntrinsics& k, const Eigen::Matrix3f& R,
                 const Vec3f& t, int u, int v) {
  float z = truth.depth.at(u, v);
  if (z <= 0) z = float(k.max_depth);
  const Vec3f p_C(float((u - k.cx) / k.fx) * z, float((v - k.cy) / k.fy) * z, z);
  return R * p_C + t;
}

// Parses "from>to share".
struct ParsedRoute {
  std::string from, to;
  double share = 0;
};
ParsedRoute ParseRoute(const std::string& entry) {
  ParsedRoute r;
  const auto gt = entry.find('>');
  const auto space = entry.find(' ', gt == std::string::npos ? 0 : gt);
  if (gt == std::string::npos || space == std::string::npos)
    throw InputError("confusion entry '" + entry + "': expected 'from>to share', e.g. 'cane>spur 0.06'");
  r.from = entry.substr(0, gt);
  r.to = entry.substr(gt + 1, space - gt - 1);
  std::istringstream is(entry.substr(space + 1));
  if (!(is >> r.share) || !(is >> std::ws).eof() || !(r.share >= 0 && r.share <= 1))
    throw InputError("confusion entry '" + entry + "': the share must be a number in [0, 1]");
  return r;
}

// The model's per-pixel buffers and the frame's truth, as raw pointers: in
// the per-pixel loops, byte stores would otherwise make the compiler reload
// every vector's data pointer.
struct Pixels {
  int8_t* label;
  uint8_t* pred;
  uint8_t* wrong;
  uint16_t* dist;
  int8_t* adjacent;
  uint64_t* keys;
  uint32_t* organ_pixels;
  const uint8_t* semantic;
  const uint16_t* instance;
  const uint8_t* ids;
  size_t n;
};

// Scored index and starting prediction (the truth) of every pixel, and the
// pixels per class; counts visible pixels per organ unless `perfect`.
std::array<int64_t, kMaxClasses> LabelPixels(const Pixels& px, const int8_t* index_of, int num,
                                             bool perfect) {
  std::array<int64_t, kMaxClasses> count{};
  for (size_t i = 0; i < px.n; ++i) {
    const int8_t k = index_of[px.semantic[i]];
    px.label[i] = k;
    px.pred[i] = k >= 0 ? px.ids[k] : ToId(SemanticClass::kBackground);
    px.wrong[i] = 0;
    if (k >= 0) ++count[k];
    if (k >= 0 && !perfect) ++px.organ_pixels[px.instance[i]];
  }
  return count;
}

// Budgets of this frame: misses per class and per route, false positives.
struct FrameBudgets {
  std::array<int64_t, kMaxClasses> miss{}, to_background{}, dilate{}, blobs{};
};

// Route: SegmentationErrorModel::Route (from, to, share), private to the model.
template <class Route>
FrameBudgets MakeBudgets(const SegmentationParams& P, const std::array<int64_t, kMaxClasses>& count,
                         const std::vector<double>& recall, const std::vector<double>& fpr,
                         const std::vector<Route>& routes, int num, Rng& rng,
                         std::vector<int64_t>& routed) {
  FrameBudgets b;
  std::array<int64_t, kMaxClasses> fp_cap{}, inflow{};
  std::array<double, kMaxClasses> jitter_fn{}, jitter_fp{};
  for (int k = 0; k < num; ++k) {
    jitter_fn[k] = std::max(0.0, rng.Normal(1.0, P.frame_jitter));
    jitter_fp[k] = std::max(0.0, rng.Normal(1.0, P.frame_jitter));
    b.miss[k] = std::min(count[k], int64_t(std::llround((1 - recall[k]) * count[k] * jitter_fn[k])));
    fp_cap[k] = int64_t(std::llround(fpr[k] * count[k] * jitter_fp[k]));
    b.to_background[k] = b.miss[k];
  }
  for (size_t r = 0; r < routes.size(); ++r) {
    const Route& route = routes[r];
    const int64_t want = std::llround(route.share * count[route.from] * jitter_fn[route.from]);
    // A route may not push its target past its false-positive budget.
    const int64_t c = std::clamp<int64_t>(std::min(want, fp_cap[route.to] - inflow[route.to]), 0,
                                          b.to_background[route.from]);
    routed[r] = c;
    inflow[route.to] += c;
    b.to_background[route.from] -= c;
  }
  for (int k = 0; k < num; ++k) {
    const int64_t rest = std::max<int64_t>(0, fp_cap[k] - inflow[k]);
    b.dilate[k] = std::llround(P.dilation_share * rest);
    b.blobs[k] = rest - b.dilate[k];
  }
  return b;
}

// Misses: per class, the highest-ranked pixels; those near the boundary
// become background, the others go to the routes' classes.
template <class Route>
void MarkMisses(const Pixels& px, const SegmentationParams& P, uint64_t seed, const float* patch,
                const float* route_field, const std::array<int64_t, kMaxClasses>& count,
                const FrameBudgets& budget, const std::vector<Route>& routes,
                const std::vector<int64_t>& routed, int num) {
  std::array<int64_t, kMaxClasses + 1> start{};
  for (int k = 0; k < num; ++k) start[k + 1] = start[k] + count[k];
  {
    std::array<int64_t, kMaxClasses> fill{};
    const float bw = float(P.boundary_weight), pw = float(P.patch_weight), ow = float(P.organ_weight);
    const uint32_t small_px = uint32_t(P.small_part_px);
    for (size_t i = 0; i < px.n; ++i) {
      const int k = px.label[i];
      if (k < 0) continue;
      const uint16_t inst = px.instance[i];
      const uint64_t organ = inst ? inst : 0x10000u + px.ids[k];
      const float bias = noise::FastNormal(noise::Hash(seed, organ));
      const bool small = inst && px.organ_pixels[inst] < small_px;
      const float score = bw * 3.0f / (3.0f + px.dist[i]) + pw * patch[i] + ow * bias +
                          (small ? 100.0f : 0.0f);
      px.keys[start[k] + fill[k]++] = noise::DescendingKey(score, uint32_t(i));
    }
  }
  for (size_t i = 0; i < px.n; ++i) px.organ_pixels[px.instance[i]] = 0;
  const float bw = float(P.boundary_weight);
  for (int k = 0; k < num; ++k) {
    uint64_t* b = px.keys + start[k];
    uint64_t* e = b + count[k];
    uint64_t* m = b + budget.miss[k];
    if (m == b) continue;
    std::nth_element(b, m, e);
    // Misses near the boundary become background (erosion) ...
    for (uint64_t* p = b; p < m; ++p) {
      const uint32_t i = noise::KeyIndex(*p);
      *p = noise::DescendingKey(bw * 3.0f / (3.0f + px.dist[i]) + route_field[i], i);
    }
    uint64_t* cur = b + budget.to_background[k];
    std::nth_element(b, cur, m);
    for (uint64_t* p = b; p < cur; ++p) {
      const uint32_t i = noise::KeyIndex(*p);
      px.pred[i] = ToId(SemanticClass::kBackground);
      px.wrong[i] = 1;
    }
    // ... the others go to confused classes in coherent patches.
    for (uint64_t* p = cur; p < m; ++p) {
      const uint32_t i = noise::KeyIndex(*p);
      *p = noise::DescendingKey(route_field[i], i);
    }
    for (size_t r = 0; r < routes.size(); ++r) {
      if (routes[r].from != k || routed[r] == 0) continue;
      uint64_t* next = cur + routed[r];
      std::nth_element(cur, next, m);
      for (uint64_t* p = cur; p < next; ++p) {
        const uint32_t i = noise::KeyIndex(*p);
        px.pred[i] = px.ids[routes[r].to];
        px.wrong[i] = 1;
      }
      cur = next;
    }
  }
}

// Background pixels within reach of a scored class, for dilation and blobs.
struct NearBackground {
  const uint32_t* pixels;
  size_t size;
};

// Collects them into `near`; returns how many.
size_t CollectNearBackground(const Pixels& px, const SegmentationParams& P, uint32_t* near) {
  size_t num_near = 0;
  const uint16_t reach =
      uint16_t(std::min(3 * std::max(P.max_dilation_px, P.blob_radius_px), int(kFar) - 1));
  for (size_t i = 0; i < px.n; ++i)
    if ((px.label[i] < 0) & (px.adjacent[i] >= 0) & (px.dist[i] <= reach)) near[num_near++] = uint32_t(i);
  return num_near;
}

// Ranks the still-correct near background pixels within max_dist_px of
// each class into keys[first[k] ..): by the blob field `blob_grid` (every
// kBlobGrid px, bilinear in between) or, without it, nearest first.
void FillCandidates(const Pixels& px, const NearBackground& near, int max_dist_px, const float* blob_grid,
                    int w, int num, Rng& rng, std::array<int64_t, kMaxClasses + 1>& first) {
  std::array<int64_t, kMaxClasses> count{};
  const uint16_t max_dist = uint16_t(std::min(3 * max_dist_px, int(kFar) - 1));
  auto eligible = [&](uint32_t i) { return !px.wrong[i] && px.dist[i] <= max_dist; };
  for (size_t j = 0; j < near.size; ++j)
    if (eligible(near.pixels[j])) ++count[px.adjacent[near.pixels[j]]];
  first[0] = 0;
  for (int k = 0; k < num; ++k) first[k + 1] = first[k] + count[k];
  std::array<int64_t, kMaxClasses> fill{};
  const int gw = (w - 1) / kBlobGrid + 2;
  for (size_t j = 0; j < near.size; ++j) {
    const uint32_t i = near.pixels[j];
    if (!eligible(i)) continue;
    float score;
    if (blob_grid) {
      const int v = int(i / uint32_t(w)), u = int(i - uint32_t(v) * uint32_t(w));
      const float x = float(u) / kBlobGrid, y = float(v) / kBlobGrid;
      const int ix = int(x), iy = int(y);
      const float tx = x - ix, ty = y - iy;
      const float* g0 = blob_grid + size_t(iy) * gw + ix;
      const float* g1 = g0 + gw;
      score = (1 - ty) * ((1 - tx) * g0[0] + tx * g0[1]) + ty * ((1 - tx) * g1[0] + tx * g1[1]);
    } else {
      // Nearest first, with ragged edges.
      score = -float(px.dist[i]) + 2.4f * float(rng.Uniform());
    }
    const int k = px.adjacent[i];
    px.keys[first[k] + fill[k]++] = noise::DescendingKey(score, i);
  }
}

// Predicts class k on up to `take` of its best candidates; returns how many.
int64_t Claim(const Pixels& px, int k, int64_t take, const std::array<int64_t, kMaxClasses + 1>& first) {
  uint64_t* b = px.keys + first[k];
  const int64_t c = std::min(take, first[k + 1] - first[k]);
  if (c <= 0) return int64_t(0);
  std::nth_element(b, b + c, px.keys + first[k + 1]);
  for (uint64_t* p = b; p < b + c; ++p) {
    const uint32_t i = noise::KeyIndex(*p);
    px.pred[i] = px.ids[k];
    px.wrong[i] = 1;
  }
  return c;
}

// Probability * 255 in integers: by distance to the boundary (px.dist, of
// the predicted classes) for correct pixels (the drop falls off over
// 1.5 px), flat for wrong ones; plus uniform noise of std
// confidence_noise, eight pixels per draw.
void WriteConfidence(const Pixels& px, const SegmentationParams& P, int num, Rng& rng, uint8_t* out_conf) {
  constexpr int kNear = 32;  // chamfer units (1/3 px) beyond which the drop is gone
  std::array<int, kNear + 2> level{};
  for (int d = 0; d <= kNear; ++d)
    level[d] = int(std::lround(255 * (P.confidence_correct -
                                      P.confidence_boundary_drop * std::exp(-d / 4.5))));
  level[kNear + 1] = int(std::lround(255 * P.confidence_wrong));
  std::array<int, 256> jitter{};
  for (int b = 0; b < 256; ++b)
    jitter[b] = int(std::lround((b - 127.5) / 127.5 * std::sqrt(3.0) * P.confidence_noise * 255));
  const int lo = int(std::ceil(255.0 / (num + 1))), hi = 255;
  uint64_t bits = 0;
  for (size_t i = 0; i < px.n; ++i) {
    if ((i & 7) == 0) bits = rng.NextU64();
    const int j = jitter[bits & 0xFF];
    bits >>= 8;
    const int base = px.wrong[i] ? level[kNear + 1] : level[std::min<int>(px.dist[i], kNear)];
    out_conf[i] = uint8_t(std::clamp(base + j, lo, hi));
  }
}

}  // namespace

const std::vector<std::string>& SegmentationPresetNames() {
  static const std::vector<std::string> names = {"perfect", "pepper_paper", "vid2cuts_ddrnet",
                                                 "moderate"};
  return names;
}

const std::vector<std::string>& SecondaryClassNames() {
  static const std::vector<std::string> names = {"wound", "dry", "bud"};
  return names;
}

SegmentationParams SegmentationParams::FromPreset(const std::string& name) {
  SegmentationParams p;
  p.preset = name;
  if (name == "perfect") return p;
  p.classes.clear();
  p.recall.clear();
  p.false_positive_ratio.clear();
  // Networks trained without the secondary mask predict none of it.
  p.secondary_classes.clear();
  p.secondary_recall.clear();
  if (name == "vid2cuts_ddrnet") {
    // Vid2Cuts table 3 (DDRNet, secondary mask): recall of cut wounds 0.17,
    // dry 0.09, buds 0.03. Its precision (0.44-0.54) is not modelled: this
    // model makes no secondary false positives (segmentation_noise.h).
    p.secondary_classes = {"wound", "dry", "bud"};
    p.secondary_recall = {0.17, 0.09, 0.03};
    // Vid2Cuts table 2 (DDRNet): one-year 0.48, two-year 0.45, stem 0.61,
    // nodes 0.23, wire 0.39, mapped onto our classes (classes.h). The paper
    // gives no precision/recall split: misses and false positives equal.
    AddClass(p, "cane", 0.48);
    AddClass(p, "spur", 0.45);
    AddClass(p, "arm", 0.45);
    AddClass(p, "cordon", 0.45);
    AddClass(p, "trunk", 0.61);
    AddClass(p, "node", 0.23);
    AddClass(p, "wire", 0.39);
    // Our estimates of where misses go: wood ages blur into each other, nodes
    // into the cane that carries them.
    p.confusion = {"cane>spur 0.06",   "cane>node 0.02",  "spur>cane 0.1",   "spur>arm 0.04",
                   "spur>cordon 0.03", "arm>cordon 0.1",  "arm>spur 0.05",   "cordon>arm 0.1",
                   "cordon>trunk 0.02", "trunk>cordon 0.05", "node>cane 0.25", "node>spur 0.05",
                   "wire>cane 0.02"};
    return p;
  }
  if (name == "pepper_paper") {
    // The pepper paper reports mIoU 74.86 % only; our per-class split keeps
    // that mean (0.75) with thin organs worst.
    AddClass(p, "stem", 0.70);
    AddClass(p, "petiole", 0.55);
    AddClass(p, "leaf", 0.88);
    AddClass(p, "fruit", 0.87);
    p.confusion = {"stem>petiole 0.06", "stem>leaf 0.03",   "petiole>stem 0.1",
                   "petiole>leaf 0.08", "leaf>petiole 0.02", "fruit>leaf 0.03"};
    return p;
  }
  if (name == "moderate") {
    // A good but imperfect network for either species (our choice).
    AddClass(p, "trunk", 0.85);
    AddClass(p, "cordon", 0.80);
    AddClass(p, "arm", 0.80);
    AddClass(p, "spur", 0.75);
    AddClass(p, "cane", 0.78);
    AddClass(p, "node", 0.55);
    AddClass(p, "wire", 0.70);
    AddClass(p, "stem", 0.80);
    AddClass(p, "petiole", 0.65);
    AddClass(p, "leaf", 0.90);
    AddClass(p, "fruit", 0.90);
    p.confusion = {"cane>spur 0.03",    "spur>cane 0.05",    "arm>cordon 0.05",
                   "cordon>arm 0.05",   "node>cane 0.15",    "stem>petiole 0.03",
                   "petiole>stem 0.06", "petiole>leaf 0.04", "leaf>petiole 0.01"};
    return p;
  }
  throw InputError("segmentation preset '" + name +
                   "' is unknown; valid presets: " + Join(SegmentationPresetNames()));
}

void SegmentationParams::Validate() const {
  if (classes.empty()) throw InputError("classes: list at least one class");
  if (recall.size() != classes.size() || false_positive_ratio.size() != classes.size()) {
    std::ostringstream os;
    os << "recall (" << recall.size() << " values) and false_positive_ratio ("
       << false_positive_ratio.size() << ") must have one value per class (" << classes.size()
       << ")";
    throw InputError(os.str());
  }
  for (size_t i = 0; i < classes.size(); ++i) {
    const auto c = ClassFromName(classes[i]);
    if (!c || *c == SemanticClass::kBackground || *c == SemanticClass::kInvalid)
      throw InputError("classes: '" + classes[i] + "' is not a class that can be scored");
    if (std::count(classes.begin(), classes.end(), classes[i]) > 1)
      throw InputError("classes: '" + classes[i] + "' is listed twice");
    if ((1 - recall[i]) * error_scale > 1 + 1e-9) {
      std::ostringstream os;
      os << "error_scale (" << error_scale << ") makes the recall of '" << classes[i]
         << "' negative";
      throw InputError(os.str());
    }
  }
  if (secondary_recall.size() != secondary_classes.size()) {
    std::ostringstream os;
    os << "secondary_recall (" << secondary_recall.size()
       << " values) must have one value per secondary class (" << secondary_classes.size() << ")";
    throw InputError(os.str());
  }
  for (size_t i = 0; i < secondary_classes.size(); ++i) {
    const std::string& name = secondary_classes[i];
    const auto& names = SecondaryClassNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError("secondary_classes: '" + name + "' is not a secondary class; valid: " + Join(names));
    if (std::count(secondary_classes.begin(), secondary_classes.end(), name) > 1)
      throw InputError("secondary_classes: '" + name + "' is listed twice");
    const double r = secondary_recall[i];
    if (!(r >= 0.0 && r <= 1.0)) {
      std::ostringstream os;
      os << "secondary_recall of '" << name << "' (" << r << ") must lie in [0, 1]";
      throw InputError(os.str());
    }
    if ((1 - r) * error_scale > 1 + 1e-9) {
      std::ostringstream os;
      os << "error_scale (" << error_scale << ") makes the secondary_recall of '" << name << "' negative";
      throw InputError(os.str());
    }
  }
  std::vector<double> routed(classes.size(), 0.0);
  for (const std::string& entry : confusion) {
    const ParsedRoute r = ParseRoute(entry);
    const auto from = std::find(classes.begin(), classes.end(), r.from);
    const auto to = std::find(classes.begin(), classes.end(), r.to);
    if (from == classes.end() || to == classes.end())
      throw InputError("confusion entry '" + entry + "': both classes must be in classes (" +
                       Join(classes) + ")");
    if (from == to) throw InputError("confusion entry '" + entry + "': a class cannot miss into itself");
    const size_t k = size_t(from - classes.begin());
    routed[k] += r.share;
    if (routed[k] > 1 - recall[k] + 1e-9) {
      std::ostringstream os;
      os << "confusion: the entries from '" << r.from << "' route " << routed[k]
         << " of its pixels, more than it misses (1 - recall = " << 1 - recall[k] << ")";
      throw InputError(os.str());
    }
  }
}

SegmentationErrorModel::SegmentationErrorModel(const SegmentationParams& params, uint64_t seed)
    : params_(params), seed_(seed) {
  params_.Validate();
  std::fill(std::begin(index_of_), std::end(index_of_), int8_t(-1));
  num_ = int(params_.classes.size());
  PB_CHECK(num_ <= kMaxClasses, "too many scored classes");
  const double s = params_.error_scale;
  perfect_ = true;
  for (int k = 0; k < num_; ++k) {
    const uint8_t id = ToId(*ClassFromName(params_.classes[k]));
    ids_.push_back(id);
    index_of_[id] = int8_t(k);
    recall_.push_back(std::clamp(1 - s * (1 - params_.recall[k]), 0.0, 1.0));
    fpr_.push_back(s * params_.false_positive_ratio[k]);
    perfect_ = perfect_ && recall_[k] == 1.0 && fpr_[k] == 0.0;
  }
  for (const std::string& entry : params_.confusion) {
    const ParsedRoute r = ParseRoute(entry);
    const int from = index_of_[ToId(*ClassFromName(r.from))];
    const int to = index_of_[ToId(*ClassFromName(r.to))];
    if (r.share * s > 0) routes_.push_back({from, to, r.share * s});
  }
  perfect_ = perfect_ && routes_.empty();
  routed_.resize(routes_.size());
  const auto& names = SecondaryClassNames();
  for (size_t k = 0; k < params_.secondary_classes.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), params_.secondary_classes[k]);
    const size_t bit = size_t(it - names.begin());
    secondary_flag_.push_back(uint8_t(1u << bit));
    secondary_recall_.push_back(std::clamp(1 - s * (1 - params_.secondary_recall[k]), 0.0, 1.0));
  }
  organ_pixels_.assign(size_t(1) << 16, 0);
}

void SegmentationErrorModel::Resize(size_t n) {
  if (label_.size() == n) return;
  label_.resize(n);
  pred_.resize(n);
  wrong_.resize(n);
  dist_.resize(n);
  adjacent_.resize(n);
  patch_.resize(n);
  route_.resize(n);
  keys_.resize(n);
  near_.resize(n);
  pred_index_.resize(n);
}

// Chamfer (3-4) distance, in thirds of a pixel, from every pixel to the
// nearest label boundary (pixels with a 4-neighbour of another label). With
// `with_adjacent`, adjacent_ carries the scored class on the near side of
// that boundary, so a background pixel knows which class it could be
// dilated into.
void SegmentationErrorModel::DistanceToBoundary(const std::vector<int8_t>& labels, int w, int h,
                                                bool with_adjacent) {
  // Seeds: pixels with a 4-neighbour of another label; `across` is the
  // first scored label seen across the boundary.
  for (int v = 0; v < h; ++v) {
    const int8_t* row = &labels[size_t(v) * w];
    const int8_t* up = v > 0 ? row - w : row;
    const int8_t* down = v + 1 < h ? row + w : row;
    uint16_t* d = &dist_[size_t(v) * w];
    int8_t* adj = &adjacent_[size_t(v) * w];
    for (int u = 0; u < w; ++u) {
      const int8_t l = row[u];
      const int8_t a = u > 0 ? row[u - 1] : l, b = u + 1 < w ? row[u + 1] : l;
      const int8_t c = up[u], e = down[u];
      const bool seed = (a != l) | (b != l) | (c != l) | (e != l);
      d[u] = seed ? 0 : kFar;
      if (with_adjacent) {
        int8_t across = l;
        if (seed && l < 0) across = a >= 0 ? a : b >= 0 ? b : c >= 0 ? c : e;
        adj[u] = seed ? across : int8_t(-1);
      }
    }
  }
  if (with_adjacent) {
    ChamferSweeps<true>(w, h);
  } else {
    ChamferSweeps<false>(w, h);
  }
}

// Forward then backward 3-4 chamfer sweep. Each row first takes the terms of
// the row swept before it (independent per pixel, so the compiler can
// vectorise them), then runs the in-row recurrence; this equals the usual
// one-pixel-at-a-time mask.
template <bool kAdjacent>
void SegmentationErrorModel::ChamferSweeps(int w, int h) {
  for (int pass = 0; pass < 2; ++pass) {
    const bool forward = pass == 0;
    for (int k = 0; k < h; ++k) {
      const int v = forward ? k : h - 1 - k;
      uint16_t* d = &dist_[size_t(v) * w];
      int8_t* adj = &adjacent_[size_t(v) * w];
      if (k > 0) {
        const int vp = forward ? v - 1 : v + 1;
        const uint16_t* dp = &dist_[size_t(vp) * w];
        const int8_t* adjp = &adjacent_[size_t(vp) * w];
        // kFar + 4 fits in uint16, so nothing wraps.
        auto relax = [&](int u, uint16_t left, uint16_t right) {
          const uint16_t mid = uint16_t(dp[u] + 3);
          if constexpr (kAdjacent) {
            // Mostly nothing changes: branches beat selects here.
            uint16_t best = d[u];
            if (mid < best) best = mid, adj[u] = adjp[u];
            if (left < best) best = left, adj[u] = adjp[u - 1];
            if (right < best) best = right, adj[u] = adjp[u + 1];
            d[u] = best;
          } else {
            d[u] = std::min({d[u], mid, left, right});
          }
        };
        relax(0, kFar, w > 1 ? uint16_t(dp[1] + 4) : kFar);
        for (int u = 1; u + 1 < w; ++u) relax(u, uint16_t(dp[u - 1] + 4), uint16_t(dp[u + 1] + 4));
        if (w > 1) relax(w - 1, uint16_t(dp[w - 2] + 4), kFar);
      }
      // The in-row recurrence, carried in registers (a store-to-load chain
      // through memory would be several times slower).
      const int first = forward ? 0 : w - 1, step = forward ? 1 : -1;
      uint16_t run = d[first];
      int8_t run_adj = adj[first];
      for (int u = first + step; u >= 0 && u < w; u += step) {
        const uint16_t c = uint16_t(run + 3), cur = d[u];
        if constexpr (kAdjacent) {
          if (c < cur) {
            adj[u] = run_adj;
          } else {
            run_adj = adj[u];
          }
        }
        run = std::min(c, cur);
        d[u] = run;
      }
    }
  }
}

// World-anchored fields on the scored pixels: channel 0 ranks misses into
// patches, channel 1 decides where the missed pixels go.
void SegmentationErrorModel::MissRanking(const RenderedFrame& truth, const CameraIntrinsics& camera,
                                         const Pose& X_WC) {
  const int w = camera.width, h = camera.height;
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Vec3f t = X_WC.translation().cast<float>();
  noise::ValueNoise3 field{noise::Hash(seed_, 0x9A7C4), float(1.0 / params_.patch_size_m)};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = size_t(v) * w + u;
      if (label_[i] < 0) continue;
      const Vec3f p = WorldPoint(truth, camera, R, t, u, v);
      float ch[4];
      field.Eval(p.x(), p.y(), p.z(), ch);
      patch_[i] = ch[0];
      route_[i] = ch[1];
    }
  }
}

// The blob field, sampled every kBlobGrid px (bilinear in between): blobs
// are many pixels wide, and background can cover most of the image.
void SegmentationErrorModel::FalsePositiveField(const RenderedFrame& truth,
                                                const CameraIntrinsics& camera, const Pose& X_WC) {
  const int w = camera.width, h = camera.height;
  const int gw = (w - 1) / kBlobGrid + 2, gh = (h - 1) / kBlobGrid + 2;
  blob_grid_.resize(size_t(gw) * gh);
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Vec3f t = X_WC.translation().cast<float>();
  noise::ValueNoise3 field{noise::Hash(seed_, 0xB10B), float(1.0 / params_.patch_size_m)};
  for (int gy = 0; gy < gh; ++gy) {
    for (int gx = 0; gx < gw; ++gx) {
      const Vec3f p = WorldPoint(truth, camera, R, t, std::min(gx * kBlobGrid, w - 1),
                                 std::min(gy * kBlobGrid, h - 1));
      float ch[4];
      field.Eval(p.x(), p.y(), p.z(), ch);
      blob_grid_[size_t(gy) * gw + gx] = ch[0];
    }
  }
}

void SegmentationErrorModel::Apply(const RenderedFrame& truth, const CameraIntrinsics& camera,
                                   const Pose& X_WC, Rng& rng, LabelImage* segmentation,
                                   ConfidenceImage* confidence) {
  const int w = camera.width, h = camera.height;
  const size_t n = size_t(w) * h;
  PB_CHECK(segmentation != nullptr && confidence != nullptr, "no output images");
  PB_CHECK(truth.semantic.width == w && truth.semantic.height == h &&
               truth.instance.data.size() == n && truth.depth.data.size() == n,
           "rendered frame does not match the camera");
  LabelImage& seg = *segmentation;
  ConfidenceImage& conf = *confidence;
  seg.width = conf.width = w;
  seg.height = conf.height = h;
  seg.data.resize(n);
  conf.data.resize(n);
  Resize(n);
  const Pixels px{.label = label_.data(),
                  .pred = pred_.data(),
                  .wrong = wrong_.data(),
                  .dist = dist_.data(),
                  .adjacent = adjacent_.data(),
                  .keys = keys_.data(),
                  .organ_pixels = organ_pixels_.data(),
                  .semantic = truth.semantic.data.data(),
                  .instance = truth.instance.data.data(),
                  .ids = ids_.data(),
                  .n = n};

  const std::array<int64_t, kMaxClasses> count = LabelPixels(px, index_of_, num_, perfect_);
  if (perfect_) {
    std::copy(pred_.begin(), pred_.end(), seg.data.begin());
    std::fill(conf.data.begin(), conf.data.end(), uint8_t(255));
    return;
  }
  DistanceToBoundary(label_, w, h, true);
  MissRanking(truth, camera, X_WC);

  FrameBudgets budget = MakeBudgets(params_, count, recall_, fpr_, routes_, num_, rng, routed_);
  MarkMisses(px, params_, seed_, patch_.data(), route_.data(), count, budget, routes_, routed_, num_);

  // False positives, first by dilation into the nearest background ...
  // Background pixels near a class, collected once for both stages.
  const size_t num_near = CollectNearBackground(px, params_, near_.data());
  const NearBackground near{near_.data(), num_near};
  std::array<int64_t, kMaxClasses + 1> first{};
  FillCandidates(px, near, params_.max_dilation_px, nullptr, w, num_, rng, first);
  int64_t blob_total = 0;
  for (int k = 0; k < num_; ++k) {
    budget.blobs[k] += budget.dilate[k] - Claim(px, k, budget.dilate[k], first);  // what dilation cannot place
    blob_total += budget.blobs[k];
  }
  // ... then as blobs where the world-anchored field peaks near the class.
  if (blob_total > 0) {
    FalsePositiveField(truth, camera, X_WC);
    FillCandidates(px, near, params_.blob_radius_px, blob_grid_.data(), w, num_, rng, first);
    for (int k = 0; k < num_; ++k) Claim(px, k, budget.blobs[k], first);
  }

  // Confidence: distance to the predicted boundaries.
  int8_t* const pred_index = pred_index_.data();
  for (size_t i = 0; i < n; ++i) pred_index[i] = index_of_[px.pred[i]];
  DistanceToBoundary(pred_index_, w, h, false);
  WriteConfidence(px, params_, num_, rng, conf.data.data());
  std::copy(pred_.begin(), pred_.end(), seg.data.begin());
}

void SegmentationErrorModel::ApplySecondary(const RenderedFrame& truth, const LabelImage& true_secondary,
                                            const LabelImage& segmentation, const CameraIntrinsics& camera,
                                            const Pose& X_WC, Rng& rng, LabelImage* secondary) {
  const int w = camera.width, h = camera.height;
  const size_t n = size_t(w) * h;
  PB_CHECK(secondary != nullptr, "no output image");
  PB_CHECK(truth.depth.data.size() == n && truth.instance.data.size() == n &&
               true_secondary.width == w && true_secondary.height == h && segmentation.width == w &&
               segmentation.height == h,
           "rendered frame, true secondary or segmentation does not match the camera");
  secondary->Assign(w, h, 0);
  Resize(n);
  // The frame's share kept per class, drawn whatever the frame shows so the
  // stream stays aligned over frames. The jitter scales the smaller of the
  // kept and the missed share: recall 1 stays exact, recall 0.03 unbiased.
  std::vector<double> share(secondary_flag_.size());
  for (size_t k = 0; k < share.size(); ++k) {
    const double r = secondary_recall_[k];
    const double j = std::max(0.0, rng.Normal(1.0, params_.frame_jitter));
    share[k] = r < 0.5 ? std::min(1.0, r * j) : std::max(0.0, 1 - (1 - r) * j);
  }
  std::array<bool, 256> plant{};
  for (int c = 0; c < 256; ++c) plant[size_t(c)] = IsPlantClass(FromId(uint8_t(c)));

  const uint8_t* ts = true_secondary.data.data();
  const uint8_t* seg = segmentation.data.data();
  const uint16_t* inst = truth.instance.data.data();
  uint8_t* out = secondary->data.data();
  uint32_t* organ_pixels = organ_pixels_.data();
  uint64_t* keys = keys_.data();
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Vec3f t = X_WC.translation().cast<float>();
  const noise::ValueNoise3 field{noise::Hash(seed_, 0x5EC0FD), float(1.0 / params_.patch_size_m)};
  const float pw = float(params_.patch_weight), ow = float(params_.organ_weight);
  const uint32_t small_px = uint32_t(params_.small_part_px);
  for (size_t k = 0; k < secondary_flag_.size(); ++k) {
    const uint8_t flag = secondary_flag_[k];
    const int channel = std::countr_zero(unsigned(flag));
    // True pixels (the recall's base, and per organ for small parts) and
    // those a flag can sit on (predicted plant).
    int64_t count = 0, eligible = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!(ts[i] & flag)) continue;
      ++count;
      ++organ_pixels[inst[i]];
      eligible += plant[seg[i]];
    }
    if (count == 0) continue;
    const int64_t keep = std::min<int64_t>(eligible, std::llround(share[k] * double(count)));
    // Misses: the highest-ranked eligible pixels; the rest is predicted.
    int64_t m = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!(ts[i] & flag) || !plant[seg[i]]) continue;
      if (keep == eligible) {
        out[i] |= flag;
        continue;
      }
      const int v = int(i / size_t(w)), u = int(i - size_t(v) * w);
      const Vec3f p = WorldPoint(truth, camera, R, t, u, v);
      float ch[4];
      field.Eval(p.x(), p.y(), p.z(), ch);
      const uint64_t organ = inst[i] ? inst[i] : 0x10000u;
      const float bias = noise::FastNormal(noise::Hash(noise::Hash(seed_, 0x5EC0B1A5ull + flag), organ));
      const bool small = inst[i] && organ_pixels[inst[i]] < small_px;
      const float score = pw * ch[channel] + ow * bias + (small ? 100.0f : 0.0f);
      keys[m++] = noise::DescendingKey(score, uint32_t(i));
    }
    for (size_t i = 0; i < n; ++i)
      if (ts[i] & flag) organ_pixels[inst[i]] = 0;
    if (keep == eligible) continue;
    const int64_t miss = eligible - keep;
    std::nth_element(keys, keys + miss, keys + eligible);
    for (int64_t j = miss; j < eligible; ++j) out[noise::KeyIndex(keys[j])] |= flag;
  }
}

}  // namespace pb::sim
