#include "pipeline/vine_organs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/stats.h"
#include "pipeline/cane_nodes.h"
#include "pipeline/disjoint_sets.h"
#include "pipeline/tube_fit.h"

namespace pb::pipeline {

void VineOrganParams::Validate() const {
  if (!(broken_window < broken_tip_length)) {
    std::ostringstream os;
    os << "broken_window (" << broken_window << ") must be shorter than broken_tip_length ("
       << broken_tip_length << "): no point of the tip has a chord on both sides";
    throw InputError(os.str());
  }
}

namespace {

using agronomy::GraphOrgan;
using agronomy::PlantGraph;

constexpr SemanticClass kWood[] = {SemanticClass::kTrunk, SemanticClass::kCordon, SemanticClass::kArm,
                                   SemanticClass::kSpur, SemanticClass::kCane};

int AgeOfClass(SemanticClass c) {
  return c == SemanticClass::kCane ? 1 : c == SemanticClass::kSpur ? 2 : 3;
}

struct Branch {
  std::vector<uint32_t> chain;  // tree vertices from the junction outwards
  int parent = -1;              // branch index
  int organ = -1;               // -1: none (part of an ancestor's organ)
};

class Builder {
 public:
  Builder(const SemanticCloud& cloud, const VineGraph& g, const VineOrganParams& params,
          double thickness_span)
      : cloud_(cloud), g_(g), params_(params), span_(thickness_span), children_(TreeChildren(g)) {
    const size_t n = g.vertices.size();
    subtree_.assign(n, 1);
    for (size_t k = g.order.size(); k-- > 1;) subtree_[g.parent[g.order[k]]] += subtree_[g.order[k]];
    vertex_organ_.assign(n, -1);
  }

  PlantGraph Run() {
    if (g_.root < 0) return graph_;
    Decompose();
    absorbed_.assign(branches_.size(), -1);
    if (head_knot_ > 0) absorbed_[head_knot_] = 0;
    for (size_t k = 0; k < branches_.size(); ++k) MakeOrgan(int(k));
    const size_t wood = graph_.organs.size();
    for (size_t o = 0; o < wood; ++o) {
      GraphOrgan& organ = graph_.organs[o];
      organ.dry = FlaggedShare(organ_vertices_[o], kSecondaryDry) >= params_.dry_share;
      if (organ.cls == SemanticClass::kCane) organ.broken = Broken(organ);
    }
    AddNodes();
    graph_.LinkChildren();
    return std::move(graph_);
  }

 private:
  Vec3 P(uint32_t v) const { return g_.vertices[v].p.cast<double>(); }
  int Rank(uint32_t v) const { return WoodRank(g_.vertices[v].cls); }

  // The point direction_length down the largest subtrees from `kid`.
  Vec3 Ahead(uint32_t from, uint32_t kid) const {
    uint32_t cur = kid;
    while ((P(cur) - P(from)).norm() < params_.direction_length && !children_[cur].empty())
      cur = *std::max_element(children_[cur].begin(), children_[cur].end(),
                              [&](uint32_t a, uint32_t b) { return subtree_[a] < subtree_[b]; });
    return P(cur);
  }

  // The branch's direction arriving at its last vertex (zero for a lone root).
  Vec3 Arriving(const std::vector<uint32_t>& chain) const {
    const uint32_t end = chain.back();
    for (size_t k = chain.size() - 1; k-- > 0;)
      if ((P(end) - P(chain[k])).norm() >= params_.direction_length || k == 0) return P(end) - P(chain[k]);
    const int p = g_.parent[end];
    return p >= 0 ? Vec3(P(end) - P(uint32_t(p))) : Vec3::Zero();
  }

  // Branches breadth first: at a junction the branch continues into the
  // most aligned child of its rank among those holding at least half the
  // vertices of the largest such child (on a ladder of vertices a short
  // side branch aligned by chance must not take the lead from the way on to
  // the rest of the vine); the others start branches.
  void Decompose() {
    branches_.push_back(Branch{{}, -1});
    std::vector<uint32_t> start{uint32_t(g_.root)};
    for (size_t k = 0; k < branches_.size(); ++k) {
      uint32_t cur = start[k];
      while (true) {
        branches_[k].chain.push_back(cur);
        const std::vector<uint32_t>& kids = children_[cur];
        if (kids.empty()) break;
        int largest = 0;
        for (uint32_t c : kids)
          if (Rank(c) == Rank(cur)) largest = std::max(largest, subtree_[c]);
        const Vec3 in = Arriving(branches_[k].chain);
        int next = -1;
        double best = -std::numeric_limits<double>::infinity();
        for (uint32_t c : kids) {
          if (Rank(c) != Rank(cur) || 2 * subtree_[c] < largest) continue;
          const Vec3 out = Ahead(cur, c) - P(cur);
          const double score =
              in.norm() > 0 && out.norm() > 0 ? in.dot(out) / (in.norm() * out.norm()) : double(subtree_[c]);
          if (score > best) best = score, next = int(c);
        }
        for (uint32_t c : kids)
          if (int(c) != next) {
            branches_.push_back(Branch{{}, int(k)});
            start.push_back(c);
          }
        if (next < 0) break;
        cur = uint32_t(next);
      }
    }
    EndRootAtHead();
  }

  // The root's branch ends at the head, where its wood splits: the first
  // vertex of its chain at which the branches leaving it hold at least half
  // the vertices off the chain. The rest of the chain (knot wood winding
  // through the head) becomes a branch that is part of the root's organ,
  // and the branches leaving it hang on that.
  void EndRootAtHead() {
    std::vector<uint32_t>& chain = branches_[0].chain;
    const std::set<uint32_t> on_chain(chain.begin(), chain.end());
    std::vector<int> off(chain.size(), 0);
    int total = 0;
    for (size_t k = 0; k < chain.size(); ++k) {
      for (uint32_t c : children_[chain[k]])
        if (!on_chain.count(c)) off[k] += subtree_[c];
      total += off[k];
    }
    size_t top = 0;
    for (int held = 0; top < chain.size(); ++top)
      if (2 * (held += off[top]) >= total) break;
    if (top + 1 >= chain.size()) return;
    std::set<uint32_t> tail(chain.begin() + top + 1, chain.end());
    Branch knot{std::vector<uint32_t>(chain.begin() + top + 1, chain.end()), 0};
    chain.resize(top + 1);
    // The knot goes right after the root (parents before children).
    for (Branch& b : branches_)
      if (b.parent > 0) ++b.parent;
    for (size_t k = 1; k < branches_.size(); ++k) {
      const int p = g_.parent[branches_[k].chain.front()];
      if (branches_[k].parent == 0 && p >= 0 && tail.count(uint32_t(p))) branches_[k].parent = 1;
    }
    branches_.insert(branches_.begin() + 1, std::move(knot));
    head_knot_ = 1;
  }

  // The organ a branch's vertices join: its own or its nearest ancestor's.
  int OrganOf(int b) const {
    while (b >= 0 && branches_[b].organ < 0) b = branches_[b].parent;
    return b >= 0 ? branches_[b].organ : -1;
  }

  SemanticClass MajorityClass(const std::vector<uint32_t>& chain) const {
    std::map<SemanticClass, size_t> count;
    for (uint32_t v : chain)
      for (uint32_t m : g_.vertices[v].members) {
        const SemanticClass c = FromId(cloud_[m].cls);
        ++count[c == SemanticClass::kNode ? SemanticClass::kCane : c];
      }
    SemanticClass best = SemanticClass::kCane;
    size_t most = 0;
    for (SemanticClass c : kWood)
      if (count[c] > most) most = count[c], best = c;
    return best;
  }

  double FlaggedShare(const std::vector<uint32_t>& vertices, uint8_t flag) const {
    size_t n = 0, flagged = 0;
    for (uint32_t v : vertices)
      for (uint32_t m : g_.vertices[v].members) ++n, flagged += (cloud_[m].secondary & flag) != 0;
    return n ? double(flagged) / double(n) : 0.0;
  }

  double RadiusAt(const GraphOrgan& o, double s) const {
    return o.radius.size() == o.axis.points().size() ? o.axis.Interpolate(o.radius, s) : 0.5 * o.diameter;
  }

  // How far beyond the parent organ's surface the tree from `start` reaches
  // while it keeps start's wood rank.
  double Reach(uint32_t start, const GraphOrgan& parent) const {
    double reach = -std::numeric_limits<double>::infinity();
    std::vector<uint32_t> stack{start};
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      double d;
      const double s = parent.axis.Project(P(v), &d);
      reach = std::max(reach, d - RadiusAt(parent, s));
      for (uint32_t c : children_[v])
        if (Rank(c) == Rank(start)) stack.push_back(c);
    }
    return reach;
  }

  // Vertices of the tree from `start` while it keeps start's wood rank.
  std::vector<uint32_t> SameRankTree(uint32_t start) const {
    std::vector<uint32_t> out{start};
    for (size_t k = 0; k < out.size(); ++k)
      for (uint32_t c : children_[out[k]])
        if (Rank(c) == Rank(start)) out.push_back(c);
    return out;
  }

  // True when the organ leaves its parent, a branch of the root organ that
  // starts at its end (the head), within head_fork_distance beyond the
  // root's surface, and the parent starts that close to the root's end: it
  // forks from the head too.
  bool AtHead(const GraphOrgan& o) const {
    if (o.parent < 0 || o.axis.empty()) return false;
    const GraphOrgan& p = graph_.organs[o.parent];
    if (p.parent < 0 || graph_.organs[p.parent].parent >= 0) return false;
    const GraphOrgan& root = graph_.organs[p.parent];
    const double head_radius = RadiusAt(root, root.axis.length());
    const double head = head_radius + params_.head_fork_distance;
    return (p.axis.points().front() - root.axis.points().back()).norm() <= head && o.attach_s <= head;
  }

  // True when two-year wood hangs on two-year wood: a shoot grows from a
  // bud of older wood, so the two rose together from that older wood and
  // the tree hung one on the other where their points merge.
  bool OnWoodOfItsAge(const GraphOrgan& o) const {
    if (o.parent < 0 || graph_.organs[o.parent].parent < 0) return false;
    return o.wood_age == 2 && graph_.organs[o.parent].wood_age == 2;
  }

  // The root's axis ends at the first point at the height of its end (the
  // vertex where its wood splits): the trunk is trained upright, and beyond
  // that point the tube's slices wind through the knot of the branches
  // leaving the head.
  void EndAtHeadHeight(GraphOrgan* root) const {
    const std::vector<Vec3>& pts = root->axis.points();
    if (pts.size() < 3 || root->radius.size() != pts.size()) return;
    const double z = pts.back().z();
    size_t end = pts.size() - 1;
    for (size_t k = 1; k < pts.size(); ++k)
      if (pts[k].z() >= z) {
        end = k;
        break;
      }
    if (end + 1 >= pts.size()) return;
    root->axis = Polyline(std::vector<Vec3>(pts.begin(), pts.begin() + end + 1));
    root->radius.resize(end + 1);
    root->diameter = 2.0 * Median(root->radius);
  }

  bool IsStub(const Branch& br, SemanticClass cls, const GraphOrgan& parent) const {
    return br.chain.size() < 2 || (cls == parent.cls && Reach(br.chain.front(), parent) < params_.min_branch_length);
  }

  // Axis, radii and diameter of `organ` from the points of `vertices`, bud
  // points left out (a bud sticks out of the tube).
  void Fit(const Branch& br, const std::vector<uint32_t>& vertices, GraphOrgan* organ) const {
    std::vector<Vec3f> points;
    for (uint32_t v : vertices)
      for (uint32_t m : g_.vertices[v].members)
        if (!(cloud_[m].secondary & kSecondaryBud)) points.push_back(cloud_[m].p);
    std::vector<Vec3> rough;
    for (size_t k = 0; k < br.chain.size(); ++k) {
      const uint32_t v = br.chain[k];
      if (k == 0 || k + 1 == br.chain.size() || (v < g_.kept.size() && g_.kept[v])) rough.push_back(P(v));
    }
    TubeFitOptions tube;
    tube.slice_length = params_.slice_length;
    const TubeFit fit = FitTube(points, Polyline(DistinctVertices(rough)), {}, tube);
    std::vector<AxisCoords> coords;
    if (!fit.axis.empty()) {
      organ->axis = fit.axis;
      organ->radius = fit.radius;
      coords = fit.coords;
    } else {
      // The chain, with the points' median distance to it as the radius.
      organ->axis = Polyline(DistinctVertices(rough));
      if (organ->axis.empty()) return;
      std::vector<double> d(points.size());
      for (size_t i = 0; i < points.size(); ++i) organ->axis.Project(points[i].cast<double>(), &d[i]);
      organ->radius.assign(organ->axis.points().size(), Median(d));
    }
    double shift = 0.0;
    if (organ->parent >= 0) {
      const GraphOrgan& p = graph_.organs[organ->parent];
      organ->attach_s = p.axis.Project(organ->axis.points().front());
      Polyline axis = organ->axis;
      shift = StartAxisAt(p.axis.PointAt(organ->attach_s), &axis, &organ->radius);
      organ->axis = axis;
    }
    organ->diameter = 2.0 * Median(organ->radius);
    if (organ->cls == SemanticClass::kCane && !coords.empty()) {
      const double span = std::min(span_, organ->axis.length());
      const ThicknessEstimate est = EstimateThickness(coords, -shift, span - shift, params_.thickness_segments);
      if (est.diameter > 0) organ->diameter = est.diameter;
    }
  }

  // A branch's organ, fitted first on its whole tree of its rank (on wood
  // wider than the spacing its chain holds one strip of the surface, the
  // side branches of the ladder the rest); the side branches of its class
  // within min_branch_length of that surface join it, and it is fitted
  // again without the others.
  void MakeOrgan(int b) {
    Branch& br = branches_[b];
    const int parent = OrganOf(br.parent);
    if (absorbed_[b] < 0 && parent >= 0 && IsStub(br, MajorityClass(br.chain), graph_.organs[parent]))
      absorbed_[b] = parent;
    if (absorbed_[b] >= 0) {
      for (uint32_t v : br.chain) organ_vertices_[absorbed_[b]].push_back(v), vertex_organ_[v] = absorbed_[b];
      return;
    }
    GraphOrgan organ;
    organ.id = int(graph_.organs.size());
    organ.cls = MajorityClass(br.chain);
    organ.parent = parent;
    organ.wood_age = AgeOfClass(organ.cls);
    const std::vector<uint32_t> whole = SameRankTree(br.chain.front());
    Fit(br, whole, &organ);
    if (parent < 0) EndAtHeadHeight(&organ);
    while (AtHead(organ) || OnWoodOfItsAge(organ)) {
      organ.parent = graph_.organs[organ.parent].parent;
      Fit(br, whole, &organ);
    }
    if (organ.axis.empty()) return;
    // Its side branches of its class that stay at its surface.
    std::vector<uint32_t> own = br.chain;
    bool all = true;
    std::vector<int> mine{b};
    for (size_t k = b + 1; k < branches_.size(); ++k) {
      const int p = branches_[k].parent;
      if (std::find(mine.begin(), mine.end(), p) == mine.end()) continue;
      if (Rank(branches_[k].chain.front()) != Rank(br.chain.front())) continue;
      if (IsStub(branches_[k], MajorityClass(branches_[k].chain), organ)) {
        absorbed_[k] = organ.id;
        mine.push_back(int(k));
        own.insert(own.end(), branches_[k].chain.begin(), branches_[k].chain.end());
      } else {
        all = false;
      }
    }
    if (!all) Fit(br, own, &organ);
    if (parent < 0) EndAtHeadHeight(&organ);
    br.organ = organ.id;
    organ_vertices_.push_back(br.chain);
    for (uint32_t v : br.chain) vertex_organ_[v] = organ.id;
    graph_.organs.push_back(std::move(organ));
  }

  // A sharp turn within the tip: chords of broken_window before and after.
  bool Broken(const GraphOrgan& o) const {
    const double len = o.axis.length(), w = params_.broken_window;
    const double cos_max = std::cos(params_.broken_angle_deg * M_PI / 180.0);
    for (double s = std::max(w, len - params_.broken_tip_length); s + w <= len; s += 0.25 * w) {
      const Vec3 a = o.axis.PointAt(s) - o.axis.PointAt(s - w), b = o.axis.PointAt(s + w) - o.axis.PointAt(s);
      if (a.norm() > 0 && b.norm() > 0 && a.dot(b) < cos_max * a.norm() * b.norm()) return true;
    }
    return false;
  }

  void AddNodes() {
    const size_t nv = g_.vertices.size();
    std::vector<char> in_tree(nv, 0);
    for (uint32_t v : g_.order) in_tree[v] = 1;
    auto is_node = [&](uint32_t v) { return in_tree[v] && g_.vertices[v].cls == SemanticClass::kNode; };
    // Node vertices connected by graph or tree edges.
    DisjointSets sets(nv);
    for (const auto& [a, b] : g_.edges)
      if (is_node(a) && is_node(b)) sets.Union(a, b);
    for (uint32_t v : g_.order)
      if (g_.parent[v] >= 0 && is_node(v) && is_node(uint32_t(g_.parent[v]))) sets.Union(v, uint32_t(g_.parent[v]));
    std::map<uint32_t, std::vector<uint32_t>> clusters;
    for (uint32_t v : g_.order)
      if (is_node(v)) clusters[sets.Find(v)].push_back(v);

    std::vector<CaneNode> drafts;
    std::map<int, std::set<uint32_t>> bud_points;  // per cane
    for (const auto& [root, vertices] : clusters) {
      CaneNode d;
      std::map<int, size_t> owners;
      for (uint32_t v : vertices) {
        for (uint32_t m : g_.vertices[v].members) d.sum += cloud_[m].p.cast<double>(), ++d.n;
        const int o = vertex_organ_[v];
        if (o >= 0 && graph_.organs[o].cls == SemanticClass::kCane) ++owners[o];
      }
      if (d.n < size_t(params_.node_min_points)) continue;
      const Vec3 centre = d.sum / double(d.n);
      size_t most = 0;
      for (const auto& [o, k] : owners)
        if (k > most) most = k, d.cane = o;
      if (d.cane < 0) d.cane = NearestCane(centre);
      if (d.cane < 0) continue;
      d.s = graph_.organs[d.cane].axis.Project(centre);
      drafts.push_back(d);
      for (uint32_t v : vertices)
        for (uint32_t m : g_.vertices[v].members)
          if (cloud_[m].secondary & kSecondaryBud) bud_points[d.cane].insert(m);
    }
    // Basal buds and the canes' own bud points.
    for (size_t o = 0; o < organ_vertices_.size(); ++o) {
      const GraphOrgan& cane = graph_.organs[o];
      if (cane.cls != SemanticClass::kCane) continue;
      const double base =
          cane.parent >= 0 ? RadiusAt(graph_.organs[cane.parent], cane.attach_s) + params_.basal_bud_span
                           : params_.basal_bud_span;
      std::vector<std::pair<double, uint32_t>> basal;
      for (uint32_t v : organ_vertices_[o])
        for (uint32_t m : g_.vertices[v].members) {
          if (!(cloud_[m].secondary & kSecondaryBud)) continue;
          bud_points[int(o)].insert(m);
          const double s = cane.axis.Project(cloud_[m].p.cast<double>());
          if (cloud_[m].cls != uint8_t(SemanticClass::kNode) && s <= base) basal.push_back({s, m});
        }
      std::sort(basal.begin(), basal.end());
      for (size_t k = 0; k < basal.size(); ++k) {
        if (k == 0 || basal[k].first - basal[k - 1].first >= params_.node_merge_distance)
          drafts.push_back(CaneNode{int(o), 0.0, Vec3::Zero(), 0, true});
        CaneNode& d = drafts.back();
        d.sum += cloud_[basal[k].second].p.cast<double>();
        ++d.n;
        d.s = cane.axis.Project(d.sum / double(d.n));
      }
    }
    // One node per cluster along each cane.
    const std::vector<CaneNode> merged =
        MergeCaneNodes(std::move(drafts), graph_.organs, params_.node_merge_distance);
    const size_t first = graph_.organs.size();
    for (const CaneNode& d : merged) {
      const GraphOrgan& cane = graph_.organs[d.cane];
      GraphOrgan node;
      node.id = int(graph_.organs.size());
      node.cls = SemanticClass::kNode;
      node.parent = d.cane;
      node.attach_s = d.s;
      node.position = cane.axis.PointAt(d.s);
      node.basal = d.basal;
      graph_.organs.push_back(std::move(node));
    }
    // Bud points to their nearest node of the cane.
    std::map<int, std::pair<Vec3, size_t>> bud_sum;
    for (const auto& [cane, pts] : bud_points)
      for (uint32_t m : pts) {
        const Vec3 p = cloud_[m].p.cast<double>();
        int best = -1;
        double best_d = params_.bud_radius;
        for (size_t k = first; k < graph_.organs.size(); ++k) {
          const GraphOrgan& n = graph_.organs[k];
          const double dist = (n.position - p).norm();
          if (n.parent == cane && dist <= best_d) best_d = dist, best = int(k);
        }
        if (best < 0) continue;
        auto& [sum, count] = bud_sum[best];
        if (count == 0) sum = Vec3::Zero();
        sum += p;
        ++count;
      }
    for (const auto& [id, sc] : bud_sum) {
      GraphOrgan& n = graph_.organs[id];
      const Vec3 t = graph_.organs[n.parent].axis.TangentAt(n.attach_s);
      Vec3 d = sc.first / double(sc.second) - n.position;
      d -= d.dot(t) * t;
      if (d.norm() > 1e-6) n.bud_direction = d.normalized();
    }
  }

  int NearestCane(const Vec3& p) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (const GraphOrgan& o : graph_.organs) {
      if (o.cls != SemanticClass::kCane) continue;
      double d;
      const double s = o.axis.Project(p, &d);
      if (d <= 3.0 * RadiusAt(o, s) + params_.bud_radius && d < best_d) best_d = d, best = o.id;
    }
    return best;
  }

  const SemanticCloud& cloud_;
  const VineGraph& g_;
  const VineOrganParams& params_;
  double span_;
  std::vector<std::vector<uint32_t>> children_;
  std::vector<int> subtree_;
  std::vector<Branch> branches_;
  std::vector<int> absorbed_;  // per branch: the organ it is part of, -1 if none yet
  int head_knot_ = -1;         // branch of the root's chain beyond the head, if any
  std::vector<int> vertex_organ_;
  std::vector<std::vector<uint32_t>> organ_vertices_;  // per wood organ, its vertices
  PlantGraph graph_;
};

}  // namespace

agronomy::PlantGraph VineGraphToPlantGraph(const SemanticCloud& cloud, const VineGraph& graph,
                                           const VineOrganParams& params, double thickness_span) {
  params.Validate();
  return Builder(cloud, graph, params, thickness_span).Run();
}

}  // namespace pb::pipeline
