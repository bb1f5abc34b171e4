#include "plants/agronomy/cane_pruning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "core/error.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::agronomy {
namespace {

constexpr int kSideA = 0, kSideB = 1;
constexpr const char* kSideName[2] = {"side A", "side B"};
// Length of a branch's start that decides its side (m): long enough to
// leave the head, short enough to stay on the branch's own half.
constexpr double kSideProbe = 0.1;
constexpr double kSourceStep = 0.001;  // m

// Scenario labels, the first part of every rule string.
constexpr const char* kScenario1 = "scenario 1: a fruiting cane and a future spur per side";
constexpr const char* kScenario2Two = "scenario 2: two fruiting canes from one side";
constexpr const char* kScenario2One = "scenario 2: one fruiting cane";
constexpr const char* kScenario3Two = "scenario 3: one-sided vine, two fruiting canes and two future spurs";
constexpr const char* kScenario3Spurs = "scenario 3: one-sided vine, one fruiting cane and two future spurs";
constexpr const char* kScenario3One = "scenario 3: one-sided vine, one fruiting cane and one future spur";
constexpr const char* kNoFruiting = "no fruiting cane candidate";

bool IsWood(const GraphOrgan& o) { return o.cls != SemanticClass::kNode && !o.axis.empty(); }

// Permanent wood stays: the trunk with its head, cordon and older arms.
bool IsPermanent(const GraphOrgan& o) {
  return o.cls == SemanticClass::kTrunk || o.cls == SemanticClass::kCordon || o.cls == SemanticClass::kArm;
}

// Wood age in years; an unknown age follows the class (Vid2Cuts mapping).
int AgeOf(const GraphOrgan& o) {
  if (o.wood_age > 0) return o.wood_age;
  return o.cls == SemanticClass::kCane ? 1 : o.cls == SemanticClass::kSpur ? 2 : 3;
}

int Root(const PlantGraph& g) {
  for (const GraphOrgan& o : g.organs)
    if (o.parent < 0 && IsWood(o)) return o.id;
  return -1;
}

Vec3 HeadOf(const PlantGraph& g, int root) { return g.organ(root).axis.points().back(); }

// Side of a branch: where its first-level ancestor (a child of the root)
// heads, along x from the head.
int SideOf(const PlantGraph& g, int root, int id) {
  int top = id;
  while (g.organ(top).parent >= 0 && g.organ(top).parent != root) top = g.organ(top).parent;
  const GraphOrgan& o = g.organ(top);
  const Vec3 p = o.cls == SemanticClass::kNode ? o.position : o.axis.PointAt(kSideProbe);
  return p.x() < HeadOf(g, root).x() ? kSideA : kSideB;
}

double DistanceFromHead(const PlantGraph& g, int root, const GraphOrgan& o) {
  return (o.axis.points().front() - HeadOf(g, root)).norm();
}

// Arc length where a branch leaves its parent's surface: its "source"
// (sampled every kSourceStep along the branch).
double SourceS(const PlantGraph& g, const GraphOrgan& o) {
  if (o.parent < 0) return 0.0;
  const GraphOrgan& p = g.organ(o.parent);
  if (p.axis.empty()) return 0.0;
  for (double s = 0; s <= o.axis.length(); s += kSourceStep) {
    double d = 0;
    const double ps = p.axis.Project(o.axis.PointAt(s), &d);
    const double pr =
        p.radius.size() == p.axis.points().size() ? p.axis.Interpolate(p.radius, ps) : 0.5 * p.diameter;
    if (d >= pr) return s;
  }
  return 0.0;
}

double DiameterAt(const GraphOrgan& o, double s) {
  return o.radius.size() == o.axis.points().size() ? 2.0 * o.axis.Interpolate(o.radius, s) : o.diameter;
}

struct CaneNodes {
  std::vector<int> basal, count;  // node ids by attach_s
};

CaneNodes NodesOf(const PlantGraph& g, int id) {
  CaneNodes n;
  for (int c : g.ChildrenOfClass(id, SemanticClass::kNode))
    (g.organ(c).basal ? n.basal : n.count).push_back(c);
  return n;
}

// The edge of a future spur: after the 2nd suitable node, i.e. count nodes
// (i, i+1) with the first bud down or sideways and the second up or
// sideways, searched from the base; the cut edge runs from node i+1 to node
// i+2. Returns the 0-based index of node i+1, or nullopt.
std::optional<size_t> FutureSpurNode(const PlantGraph& g, const GraphOrgan& cane, const CaneNodes& nodes,
                                     const CanePruningParams& params) {
  auto orient = [&](int id) {
    const GraphOrgan& n = g.organ(id);
    return ClassifyBud(n.bud_direction, cane.axis.TangentAt(n.attach_s), params.bud_vertical_deg);
  };
  for (size_t i = 0; i + 2 < nodes.count.size() && int(i) + 2 <= params.future_spur_max_node; ++i) {
    const BudOrientation a = orient(nodes.count[i]), b = orient(nodes.count[i + 1]);
    const bool source_ok = a == BudOrientation::kDown || a == BudOrientation::kSide;
    const bool target_ok = b == BudOrientation::kUp || b == BudOrientation::kSide;
    if (source_ok && target_ok) return i + 1;
  }
  return std::nullopt;
}

// A cut on `organ` at `s` valid over [lo, hi].
Cut MakeCut(const GraphOrgan& organ, double s, double lo, double hi, CutType type, int region,
            std::string rule) {
  const double len = organ.axis.length();
  Cut cut;
  cut.type = type;
  cut.organ = organ.id;
  cut.region = region;
  cut.valid_s0 = std::clamp(std::min(lo, hi), 0.0, len);
  cut.valid_s1 = std::clamp(std::max(lo, hi), 0.0, len);
  cut.s = std::clamp(s, cut.valid_s0, cut.valid_s1);
  cut.position = organ.axis.PointAt(cut.s);
  cut.axis = organ.axis.TangentAt(cut.s);
  cut.diameter = DiameterAt(organ, cut.s);
  cut.rule = std::move(rule);
  return cut;
}

// The regions of CaneSides with their side index.
std::vector<std::pair<int, GraphRegion>> SideRegions(const PlantGraph& graph, int root) {
  std::vector<std::pair<int, GraphRegion>> out;
  if (root < 0) return out;
  const Vec3 head = HeadOf(graph, root);
  bool wood[2] = {false, false};
  std::vector<std::pair<double, int>> canes[2];
  for (const GraphOrgan& o : graph.organs) {
    if (!IsWood(o) || o.id == root) continue;
    const int side = SideOf(graph, root, o.id);
    wood[side] = true;
    if (o.cls == SemanticClass::kCane) canes[side].push_back({DistanceFromHead(graph, root, o), o.id});
  }
  for (int side : {kSideA, kSideB}) {
    if (!wood[side]) continue;
    std::sort(canes[side].begin(), canes[side].end());
    GraphRegion r;
    r.id = int(out.size());
    r.base_organ = root;
    for (const auto& [d, id] : canes[side]) r.canes.push_back(id);
    r.anchor = r.canes.empty() ? Vec3(head + Vec3((side == kSideA ? -1 : 1) * kSideProbe, 0, 0))
                               : graph.organ(r.canes.front()).axis.points().front();
    out.emplace_back(side, std::move(r));
  }
  return out;
}

enum class Role { kNone, kFruiting, kFutureSpur };

struct Choice {
  Role role = Role::kNone;
  std::string note;  // scenario 4 remark on the branch, if any
};

class VinePruner {
 public:
  VinePruner(const PlantGraph& graph, const CanePruningParams& params)
      : g_(graph), params_(params), root_(Root(graph)) {}

  std::vector<Cut> Run() {
    if (root_ < 0) return {};
    for (const auto& [side, region] : SideRegions(g_, root_)) region_of_side_[side] = region.id;
    const std::vector<CaneRank> ranks = RankCanes(g_, params_);
    Choose(ranks);
    Traverse(root_, std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < cuts_.size(); ++i) cuts_[i].id = int(i);
    return std::move(cuts_);
  }

 private:
  // Step 2: the fruiting canes and future spurs, scenarios 1-4.
  void Choose(const std::vector<CaneRank>& ranks) {
    // Per side, the candidates of each role best first by that role's
    // subset score (ties: the overall ranking).
    std::vector<const CaneRank*> side[2], by_role[2][2];
    for (const CaneRank& r : ranks) side[r.side].push_back(&r);
    for (int s : {kSideA, kSideB})
      for (int role : {0, 1}) {
        auto& list = by_role[s][role];
        for (const CaneRank* r : side[s])
          if (role == 0 ? r->fruiting_ok : r->future_spur_ok) list.push_back(r);
        std::stable_sort(list.begin(), list.end(), [&](const CaneRank* a, const CaneRank* b) {
          const double sa = role == 0 ? a->fruiting_score : a->future_spur_score;
          const double sb = role == 0 ? b->fruiting_score : b->future_spur_score;
          return sa > sb;
        });
      }
    auto next = [&](int s, bool fruiting) -> const CaneRank* {
      for (const CaneRank* r : by_role[s][fruiting ? 0 : 1])
        if (!choice_.count(r->organ)) return r;
      return nullptr;
    };
    // One fruiting cane and one future spur on side s; scenario 4 settles a
    // branch ranked first for both roles by its subset scores.
    auto pick_side = [&](int s) {
      const CaneRank* fc = next(s, true);
      const CaneRank* fs = next(s, false);
      if (fc && fs && fc == fs) {
        const bool as_fruiting = fc->fruiting_score >= fc->future_spur_score;
        choice_[fc->organ] = {as_fruiting ? Role::kFruiting : Role::kFutureSpur,
                              as_fruiting ? "" : " (scenario 4: ranked first for both roles)"};
        const CaneRank* other = next(s, !as_fruiting);
        if (other)
          choice_[other->organ] = {as_fruiting ? Role::kFutureSpur : Role::kFruiting,
                                   as_fruiting ? " (scenario 4: the branch ranked first for both "
                                                 "roles stays the fruiting cane)"
                                               : ""};
        return;
      }
      if (fc) choice_[fc->organ] = {Role::kFruiting, ""};
      if (fs) choice_[fs->organ] = {Role::kFutureSpur, ""};
    };
    auto has = [&](int s, Role role) {
      for (const CaneRank* r : side[s]) {
        const auto it = choice_.find(r->organ);
        if (it != choice_.end() && it->second.role == role) return true;
      }
      return false;
    };
    const bool wood[2] = {!side[kSideA].empty(), !side[kSideB].empty()};
    if (wood[kSideA] && wood[kSideB]) {
      pick_side(kSideA);
      pick_side(kSideB);
      const bool fc[2] = {has(kSideA, Role::kFruiting), has(kSideB, Role::kFruiting)};
      if (fc[kSideA] && fc[kSideB]) {
        scenario_ = kScenario1;
      } else if (fc[kSideA] || fc[kSideB]) {
        // Scenario 2: the side with candidates may give both fruiting canes.
        const CaneRank* second = next(fc[kSideA] ? kSideA : kSideB, true);
        if (second) choice_[second->organ] = {Role::kFruiting, ""};
        scenario_ = second ? kScenario2Two : kScenario2One;
      } else {
        scenario_ = kNoFruiting;
      }
    } else if (wood[kSideA] || wood[kSideB]) {
      // Scenario 3: a one-sided vine takes two future spurs when it has the
      // candidates, then scenario 2 decides on a second fruiting cane.
      const int s = wood[kSideA] ? kSideA : kSideB;
      int eligible = 0;
      for (const CaneRank* r : side[s]) eligible += r->fruiting_ok || r->future_spur_ok;
      pick_side(s);
      if (!has(s, Role::kFruiting)) {
        scenario_ = kNoFruiting;
      } else if (eligible >= 3 && next(s, false)) {
        choice_[next(s, false)->organ] = {Role::kFutureSpur, ""};
        const CaneRank* second = next(s, true);
        if (second) choice_[second->organ] = {Role::kFruiting, ""};
        scenario_ = second ? kScenario3Two : kScenario3Spurs;
      } else {
        scenario_ = kScenario3One;
      }
    }
    // needed_: kept canes and the wood that carries them.
    for (const auto& [id, c] : choice_)
      for (int o = id; o >= 0; o = g_.organ(o).parent) needed_.insert(o);
  }

  int RegionOf(int id) const { return region_of_side_[SideOf(g_, root_, id)]; }

  std::string Rule(const std::string& action) const { return scenario_ + "; " + action; }

  // Step 3: cuts on the wood growing from `id`, for children attached below
  // `below_s` (those above go with a cut of `id` itself).
  void Traverse(int id, double below_s) {
    for (int c : g_.organ(id).children) {
      const GraphOrgan& child = g_.organ(c);
      if (!IsWood(child) || child.attach_s >= below_s) continue;
      const auto chosen = choice_.find(c);
      if (chosen != choice_.end()) {
        if (chosen->second.role == Role::kFutureSpur) CutFutureSpur(child, chosen->second.note);
        Traverse(c, std::numeric_limits<double>::infinity());
      } else if (needed_.count(c)) {
        Traverse(c, CutAboveKept(child));
      } else if (child.dry) {
        RemoveDry(child);
      } else if (IsPermanent(child)) {
        Traverse(c, std::numeric_limits<double>::infinity());
      } else if (AgeOf(child) >= 2) {
        RemoveTwoYear(child, SourceS(g_, child),
                      "two-year-old wood, cut at (min_d + max_d) / 2 past its source");
      } else {
        RemoveOneYear(child);
      }
    }
  }

  void CutFutureSpur(const GraphOrgan& cane, const std::string& note) {
    const CaneNodes nodes = NodesOf(g_, cane.id);
    const auto k = FutureSpurNode(g_, cane, nodes, params_);
    PB_CHECK(k.has_value(), "a future spur without its node pair");
    const double a = g_.organ(nodes.count[*k]).attach_s, b = g_.organ(nodes.count[*k + 1]).attach_s;
    const double m = params_.interval_margin * (b - a);
    cuts_.push_back(
        MakeCut(cane, 0.5 * (a + b), a + m, b - m, CutType::kFutureSpur, RegionOf(cane.id),
                Rule(std::string("future spur") + note + ", " + kSideName[SideOf(g_, root_, cane.id)] +
                     ": cut after the 2nd suitable node, middle of the edge")));
  }

  // The cane is removed above its (first) basal bud at the table's epsilon,
  // or at epsilon past its source when it has none; the interval ends short
  // of the next node.
  void RemoveOneYear(const GraphOrgan& cane) {
    const CaneNodes nodes = NodesOf(g_, cane.id);
    const bool basal = !nodes.basal.empty();
    const double from = basal ? g_.organ(nodes.basal.front()).attach_s : SourceS(g_, cane);
    double hi = std::min(from + 2 * params_.eps_distance, cane.axis.length());
    for (int n : g_.ChildrenOfClass(cane.id, SemanticClass::kNode))
      if (g_.organ(n).attach_s > from + 1e-9) {
        hi = std::min(hi, from + (1 - params_.interval_margin) * (g_.organ(n).attach_s - from));
        break;
      }
    const double eps = std::min(params_.eps_distance, hi - from);
    cuts_.push_back(MakeCut(cane, from + eps, from + 0.5 * eps, hi, CutType::kRemoveOneYear,
                            RegionOf(cane.id),
                            Rule(basal ? "other one-year cane, cut after its basal bud at eps distance"
                                       : "other one-year cane without a basal bud, cut at eps distance")));
  }

  // Two-year-old wood from arc length `from` (its source, or the attachment
  // of the kept cane it carries): min_d is its thickness, max_d reaches the
  // next node or branch above `from`.
  void RemoveTwoYear(const GraphOrgan& wood, double from, const std::string& action) {
    double next = wood.axis.length();
    for (int c : wood.children)
      if (g_.organ(c).attach_s > from + 1e-9) {
        next = std::min(next, g_.organ(c).attach_s);
        break;
      }
    const double min_d = DiameterAt(wood, from), max_d = next - from;
    double lo = from + min_d, hi = from + max_d * (1 - params_.interval_margin);
    if (hi - lo < 0.002) {  // a stub shorter than its thickness: the middle half of it
      lo = from + 0.25 * max_d;
      hi = from + 0.75 * max_d;
    }
    cuts_.push_back(MakeCut(wood, from + 0.5 * (min_d + max_d), lo, hi, CutType::kRemoveTwoYear,
                            RegionOf(wood.id), Rule(action)));
  }

  // Wood that carries kept canes is cut above the highest of them; returns
  // the arc length below which its other branches remain.
  double CutAboveKept(const GraphOrgan& wood) {
    double kept = 0.0;
    for (int c : wood.children)
      if (needed_.count(c)) kept = std::max(kept, g_.organ(c).attach_s);
    const double rest = wood.axis.length() - kept;
    if (IsPermanent(wood) || rest < 2 * DiameterAt(wood, kept))
      return std::numeric_limits<double>::infinity();
    RemoveTwoYear(wood, kept, "two-year-old wood above a kept cane, cut at (min_d + max_d) / 2 past it");
    return cuts_.back().s;
  }

  void RemoveDry(const GraphOrgan& wood) {
    const double from = SourceS(g_, wood);
    cuts_.push_back(
        MakeCut(wood, from, from, from + std::min(DiameterAt(wood, from), 0.5 * (wood.axis.length() - from)),
                CutType::kRemoveDry, RegionOf(wood.id), Rule("dry wood, cut at its base without distance")));
  }

  const PlantGraph& g_;
  const CanePruningParams& params_;
  const int root_;
  int region_of_side_[2] = {-1, -1};
  std::map<int, Choice> choice_;
  std::set<int> needed_;
  std::string scenario_ = kNoFruiting;
  std::vector<Cut> cuts_;
};

}  // namespace

void CanePruningParams::Validate() const {
  auto fail = [](const std::string& m) { throw InputError(m); };
  if (!(thickness_min <= thickness_max))
    fail("thickness_min (" + FormatDouble(thickness_min) + ") must not exceed thickness_max (" +
         FormatDouble(thickness_max) + ")");
  if (!(fruiting_min_length > 0))
    fail("fruiting_min_length (" + FormatDouble(fruiting_min_length) + ") must be positive");
  if (fruiting_min_nodes < 1)
    fail("fruiting_min_nodes (" + std::to_string(fruiting_min_nodes) + ") must be at least 1");
  if (future_spur_max_node < 2)
    fail("future_spur_max_node (" + std::to_string(future_spur_max_node) + ") must be at least 2");
  if (!(far_distance > 0)) fail("far_distance (" + FormatDouble(far_distance) + ") must be positive");
  if (!(eps_distance > 0)) fail("eps_distance (" + FormatDouble(eps_distance) + ") must be positive");
  if (!(interval_margin >= 0 && interval_margin < 0.5))
    fail("interval_margin (" + FormatDouble(interval_margin) + ") must be in [0, 0.5)");
  if (!(bud_vertical_deg > 0 && bud_vertical_deg < 90))
    fail("bud_vertical_deg (" + FormatDouble(bud_vertical_deg) + ") must be in (0, 90)");
}

std::string_view BudOrientationName(BudOrientation b) {
  switch (b) {
    case BudOrientation::kUp:
      return "up";
    case BudOrientation::kDown:
      return "down";
    case BudOrientation::kSide:
      return "side";
    default:
      return "unknown";
  }
}

BudOrientation ClassifyBud(const Vec3& bud_direction, const Vec3& branch_tangent, double vertical_deg) {
  if (bud_direction.norm() < 1e-9 || branch_tangent.norm() < 1e-9) return BudOrientation::kUnknown;
  const Vec3 t = branch_tangent.normalized();
  const Vec3 perp = bud_direction - bud_direction.dot(t) * t;
  if (perp.norm() < 1e-9) return BudOrientation::kUnknown;
  const double limit = std::sin(vertical_deg * std::numbers::pi / 180.0);
  const double z = perp.normalized().z();
  return z > limit ? BudOrientation::kUp : z < -limit ? BudOrientation::kDown : BudOrientation::kSide;
}

std::vector<GraphRegion> CaneSides(const PlantGraph& graph) {
  std::vector<GraphRegion> out;
  for (auto& [side, region] : SideRegions(graph, Root(graph))) out.push_back(std::move(region));
  return out;
}

std::vector<CaneRank> RankCanes(const PlantGraph& graph, const CanePruningParams& p) {
  const int root = Root(graph);
  std::vector<CaneRank> out;
  if (root < 0) return out;
  for (const GraphOrgan& o : graph.organs) {
    if (o.cls != SemanticClass::kCane || o.axis.empty() || o.dry) continue;
    const CaneNodes nodes = NodesOf(graph, o.id);
    const double length = o.axis.length();
    const double dist = DistanceFromHead(graph, root, o);
    const double d = o.diameter;  // over PruningRules::thickness_span (the graph's builder)
    const bool one_year = AgeOf(o) == 1;
    const bool buds = FutureSpurNode(graph, o, nodes, p).has_value();
    const double age = one_year ? p.reward_one_year : -p.penalty_two_year;
    // Length and nodes saturate at twice the minimum: a long cane can still
    // rank as a spur when it sits close to the head (scenario 4).
    const double len = p.reward_length * std::min(1.0, length / (2 * p.fruiting_min_length));
    const double cnt =
        p.reward_nodes * std::min(1.0, double(nodes.count.size()) / (2.0 * p.fruiting_min_nodes));
    const double bud = buds ? p.reward_buds : 0.0;
    const double thick = d >= p.thickness_min && d <= p.thickness_max ? p.reward_thickness : 0.0;
    const double pos = p.reward_position * std::max(0.0, 1.0 - dist / p.far_distance);
    const double broken = o.broken ? p.penalty_broken : 0.0;
    const double shrt = length < p.short_length ? p.penalty_short : 0.0;
    const double far = dist > p.far_distance ? p.penalty_far : 0.0;
    CaneRank r;
    r.organ = o.id;
    r.side = SideOf(graph, root, o.id);
    r.score = age + len + cnt + bud + thick + pos - broken - shrt - far;
    // The subsets that speak for each role (scenario 4), normalised by their
    // largest reward so that the two compare.
    const double fc_max = p.reward_one_year + p.reward_length + p.reward_nodes + p.reward_thickness;
    const double fs_max = p.reward_one_year + p.reward_buds + p.reward_position + p.reward_thickness;
    r.fruiting_score = fc_max > 0 ? (age + len + cnt + thick - broken - shrt) / fc_max : 0.0;
    r.future_spur_score = fs_max > 0 ? (age + bud + pos + thick - broken - far) / fs_max : 0.0;
    r.fruiting_ok = one_year && !o.broken && length >= p.fruiting_min_length &&
                    int(nodes.count.size()) >= p.fruiting_min_nodes;
    r.future_spur_ok = one_year && buds && dist <= p.far_distance;
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const CaneRank& a, const CaneRank& b) {
    if (a.side != b.side) return a.side < b.side;
    if (a.score != b.score) return a.score > b.score;
    return a.organ < b.organ;
  });
  return out;
}

std::vector<Cut> PruneCanes(const PlantGraph& graph, const CanePruningParams& params) {
  params.Validate();
  return VinePruner(graph, params).Run();
}

}  // namespace pb::agronomy
