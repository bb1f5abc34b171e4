#include "pipeline/vinum_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "core/stats.h"
#include "pipeline/branch_tracing.h"
#include "pipeline/neighbors.h"
#include "pipeline/tube_fit.h"

namespace pb::pipeline {
namespace {

using agronomy::GraphOrgan;
using agronomy::GraphRegion;
using agronomy::PlantGraph;

constexpr SemanticClass kOrder[] = {SemanticClass::kCordon, SemanticClass::kArm,
                                    SemanticClass::kSpur, SemanticClass::kCane};

// An instance's points (a cane's with its node points: the cane organ holds
// its nodes) and the organ it became.
struct Piece {
  const Instance* inst = nullptr;
  std::vector<Vec3f> points;
  int organ = -1;
};

// Every piece's points in one grid, each with its piece, for the 1 mm
// contact counts.
class ContactIndex {
 public:
  ContactIndex(const std::vector<Piece>& pieces, double distance) : distance_(distance) {
    for (size_t k = 0; k < pieces.size(); ++k)
      for (const Vec3f& p : pieces[k].points) {
        points_.push_back(p);
        piece_.push_back(int(k));
      }
    grid_ = std::make_unique<PointGrid>(points_, distance);
  }

  // Per other piece, the child's points (indices, ascending) within the
  // distance of one of its points.
  std::map<int, std::vector<uint32_t>> Touching(const std::vector<Vec3f>& child, int self) const {
    std::map<int, std::vector<uint32_t>> out;
    std::vector<int> hit;
    for (uint32_t c = 0; c < child.size(); ++c) {
      hit.clear();
      grid_->ForEachWithin(child[c], distance_, [&](uint32_t i, float) {
        const int k = piece_[i];
        if (k != self && std::find(hit.begin(), hit.end(), k) == hit.end()) hit.push_back(k);
      });
      for (int k : hit) out[k].push_back(c);
    }
    return out;
  }

 private:
  double distance_;
  std::vector<Vec3f> points_;
  std::vector<int> piece_;
  std::unique_ptr<PointGrid> grid_;
};

// The organ's axis from the end touching its parent (`sources`: indices of
// its touching points; none: from its lowest point).
bool FitAxis(const std::vector<Vec3f>& points, const std::vector<uint32_t>& sources,
             double slice, GraphOrgan* organ) {
  // One path per organ: no side branch is long enough to split it off.
  constexpr double kNoBranches = 1e9;
  const std::vector<WoodBranch> branches = TraceBranches(points, sources, slice, kNoBranches);
  if (branches.empty() || branches[0].rough_axis.empty()) return false;
  const WoodBranch& b = branches[0];
  std::vector<Vec3f> pts;
  std::vector<int> hints;
  for (size_t k = 0; k < b.points.size(); ++k) {
    pts.push_back(points[b.points[k]]);
    hints.push_back(b.hints[k]);
  }
  TubeFitOptions tube;
  tube.slice_length = slice;
  const TubeFit fit = FitTube(pts, b.rough_axis, hints, tube);
  if (fit.axis.empty()) return false;
  organ->axis = fit.axis;
  organ->radius = fit.radius;
  organ->diameter = 2.0 * Median(organ->radius);
  return true;
}

Vec3 Centroid(const std::vector<Vec3f>& points) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3f& p : points) sum += p.cast<double>();
  return points.empty() ? sum : Vec3(sum / double(points.size()));
}

Vec3 Centroid(const std::vector<Vec3f>& points, const std::vector<uint32_t>& subset) {
  Vec3 sum = Vec3::Zero();
  for (uint32_t i : subset) sum += points[i].cast<double>();
  return subset.empty() ? sum : Vec3(sum / double(subset.size()));
}

// Distance from `p` to the nearest point of any cordon piece, infinity
// without a cordon.
double DistanceToCordon(const std::vector<Piece>& pieces, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Piece& piece : pieces) {
    if (piece.inst->cls != SemanticClass::kCordon) continue;
    for (const Vec3f& q : piece.points) best = std::min(best, (q.cast<double>() - p).norm());
  }
  return best;
}

}  // namespace

bool IsTable3Parent(SemanticClass child, SemanticClass parent) {
  switch (child) {
    case SemanticClass::kArm:
      return parent == SemanticClass::kCordon;
    case SemanticClass::kSpur:
      return parent == SemanticClass::kCordon || parent == SemanticClass::kArm;
    case SemanticClass::kCane:
      return parent == SemanticClass::kCordon || parent == SemanticClass::kArm ||
             parent == SemanticClass::kSpur;
    default:
      return false;
  }
}

PlantGraph BuildVinumGraph(const std::vector<Instance>& instances, const VinumGraphParams& params) {
  std::vector<Piece> pieces;
  for (SemanticClass cls : kOrder)
    for (const Instance& inst : instances) {
      if (inst.cls != cls) continue;
      Piece piece;
      piece.inst = &inst;
      piece.points = inst.points;
      piece.points.insert(piece.points.end(), inst.node_points.begin(), inst.node_points.end());
      if (!piece.points.empty()) pieces.push_back(std::move(piece));
    }
  const ContactIndex contacts(pieces, params.attach_distance);

  PlantGraph graph;
  std::vector<GraphOrgan>& organs = graph.organs;
  std::vector<int> organ_of_instance(instances.size(), -1);
  for (size_t k = 0; k < pieces.size(); ++k) {
    Piece& piece = pieces[k];
    GraphOrgan organ;
    organ.cls = piece.inst->cls;
    // The parent: the organ of a table-3 parent class (built before, as the
    // classes come in table order) touching the most of the child's points.
    const std::map<int, std::vector<uint32_t>> touching = contacts.Touching(piece.points, int(k));
    const std::vector<uint32_t>* contact = nullptr;
    for (const auto& [other, pts] : touching) {
      const int o = pieces[other].organ;
      if (o < 0 || !IsTable3Parent(organ.cls, organs[o].cls)) continue;
      if (!contact || pts.size() > contact->size()) {
        organ.parent = o;
        contact = &pts;
      }
    }
    const double needed = std::max(1.0, params.attach_min_share * double(piece.points.size()));
    if (contact && double(contact->size()) < needed) {
      organ.parent = -1;
      contact = nullptr;
    }
    const std::vector<uint32_t> sources = contact ? *contact : std::vector<uint32_t>{};
    if (!FitAxis(piece.points, sources, params.slice_length, &organ)) continue;
    if (organ.parent >= 0)
      organ.attach_s = organs[organ.parent].axis.Project(Centroid(piece.points, *contact));
    if (organ.cls == SemanticClass::kCane) {
      organ.diameter = LateralEdgeThickness(piece.inst->points, params.thickness);
    }
    organ.id = int(organs.size());
    piece.organ = organ.id;
    organ_of_instance[piece.inst->id] = organ.id;
    organs.push_back(std::move(organ));
  }

  // Nodes: each cane's own node clusters, at their centres.
  struct NodeAt {
    int cane;
    double s;
    Vec3 centre;
  };
  std::vector<NodeAt> nodes;
  for (const Instance& inst : instances) {
    if (inst.cls != SemanticClass::kNode || inst.cane_id < 0 || inst.points.empty()) continue;
    const int cane = organ_of_instance[inst.cane_id];
    if (cane < 0) continue;
    const Vec3 c = Centroid(inst.points);
    nodes.push_back({cane, organs[cane].axis.Project(c), c});
  }
  std::sort(nodes.begin(), nodes.end(), [](const NodeAt& a, const NodeAt& b) {
    return a.cane != b.cane ? a.cane < b.cane : a.s < b.s;
  });
  for (const NodeAt& n : nodes) {
    GraphOrgan node;
    node.id = int(organs.size());
    node.cls = SemanticClass::kNode;
    node.parent = n.cane;
    node.attach_s = n.s;
    node.position = n.centre;
    organs.push_back(std::move(node));
  }

  // Regions: a spur or an arm with its canes, the one closest to the cordon
  // first (the basal cane); without a cordon, by where they leave the base.
  for (const GraphOrgan& base : organs) {
    if (base.cls != SemanticClass::kSpur && base.cls != SemanticClass::kArm) continue;
    std::vector<std::pair<double, int>> canes;
    for (const GraphOrgan& c : organs)
      if (c.cls == SemanticClass::kCane && c.parent == base.id) {
        const double d = DistanceToCordon(pieces, c.axis.points().front());
        canes.emplace_back(std::isfinite(d) ? d : c.attach_s, c.id);
      }
    if (canes.empty()) continue;
    std::sort(canes.begin(), canes.end());
    GraphRegion region;
    region.id = int(graph.regions.size());
    region.base_organ = base.id;
    for (const auto& [d, id] : canes) region.canes.push_back(id);
    region.anchor = base.axis.points().front();
    graph.regions.push_back(std::move(region));
  }
  graph.LinkChildren();
  return graph;
}

}  // namespace pb::pipeline
