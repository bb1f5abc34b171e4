#include "plants/agronomy/spur_pruning.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "core/error.h"

namespace pb::agronomy {
namespace {

// Threshold as printed in rule strings, in mm ("7", "6.5"); rounded to a
// micrometre so 0.007 does not print as 7.000000000000001.
std::string ThresholdMm(double threshold) {
  std::string s = FormatDouble(std::round(threshold * 1e6) / 1e3);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s + " mm";
}

std::string CaneCount(size_t n) { return std::to_string(n) + (n == 1 ? " cane" : " canes"); }

// A cut on `organ` between arc lengths a and b: the canonical point at the
// midpoint (the paper's placement), valid over the interval minus `margin`
// of its length at each end.
Cut CutBetween(const GraphOrgan& organ, double a, double b, CutType type, int region, double margin,
               std::string rule) {
  const double s0 = std::min(a, b), s1 = std::max(a, b);
  Cut cut;
  cut.type = type;
  cut.organ = organ.id;
  cut.region = region;
  cut.s = 0.5 * (s0 + s1);
  cut.valid_s0 = s0 + margin * (s1 - s0);
  cut.valid_s1 = s1 - margin * (s1 - s0);
  cut.position = organ.axis.PointAt(cut.s);
  cut.axis = organ.axis.TangentAt(cut.s);
  cut.diameter = organ.radius.size() == organ.axis.points().size()
                     ? 2.0 * organ.axis.Interpolate(organ.radius, cut.s)
                     : organ.diameter;
  cut.rule = std::move(rule);
  return cut;
}

class RegionPruner {
 public:
  RegionPruner(const PlantGraph& graph, const GraphRegion& region, const SpurPruningParams& params)
      : graph_(graph),
        region_(region),
        params_(params),
        threshold_(ThresholdMm(params.thickness_threshold)) {}

  // Fig. 5 applied to `canes` (ordered from the base). Regions with more than
  // three canes are treated like three: a thick lowest cane becomes the
  // replacement, a thin one is cut to its base bud and the rule recurses on
  // the remaining canes, so 4 canes reduce to the 3-cane case and so on.
  void Apply(std::span<const int> canes, const std::string& context) {
    if (canes.empty()) return;
    const GraphOrgan& lowest = graph_.organ(canes[0]);
    const bool thick = lowest.diameter >= params_.thickness_threshold;  // exactly T counts as thick
    const std::string branch = context + CaneCount(canes.size()) + (canes.size() == 1 ? ", " : ", lowest ") +
                               (thick ? ">= " : "< ") + threshold_ + ": ";
    if (!thick) {
      KeepNodes(lowest, params_.base_bud_nodes, CutType::kBaseBud, branch + "base-bud cut");
      Apply(canes.subspan(1), branch + "base-bud cut; then ");
      return;
    }
    if (canes.size() == 1) {
      KeepNodes(lowest, params_.spur_nodes, CutType::kSpur, branch + "spur cut");
      return;
    }
    const bool replacement = canes.size() >= 3;
    KeepNodes(lowest, params_.spur_nodes, replacement ? CutType::kReplacement : CutType::kSpur,
              branch + (replacement ? "replacement cut" : "spur cut"));
    RemoveAbove(lowest, graph_.organ(canes[1]), branch + "remove the rest of the region");
  }

  std::vector<Cut> TakeCuts() { return std::move(cuts_); }

 private:
  // Shortens `cane` to its first `keep` count nodes: the cut lies between
  // node `keep` and node `keep + 1`. Basal buds are not count nodes. A cane
  // with no node above the kept ones already is that short, so it gets no cut.
  void KeepNodes(const GraphOrgan& cane, int keep, CutType type, std::string rule) {
    if (cane.axis.empty() || keep < 1) return;
    std::vector<int> nodes = graph_.ChildrenOfClass(cane.id, SemanticClass::kNode);
    std::erase_if(nodes, [&](int id) { return graph_.organ(id).basal; });
    if (nodes.size() <= size_t(keep)) return;
    const double a = graph_.organ(nodes[size_t(keep) - 1]).attach_s;
    const double b = graph_.organ(nodes[size_t(keep)]).attach_s;
    cuts_.push_back(CutBetween(cane, a, b, type, region_.id, params_.interval_margin, std::move(rule)));
  }

  // Removes the old wood of the region above the kept cane: a cut on the base
  // organ midway between the lower extremities of the kept cane and the cane
  // above it. Without a base organ axis there is nowhere to place it.
  void RemoveAbove(const GraphOrgan& kept, const GraphOrgan& next, std::string rule) {
    if (region_.base_organ < 0) return;
    const GraphOrgan& base = graph_.organ(region_.base_organ);
    if (base.axis.empty()) return;
    cuts_.push_back(CutBetween(base, kept.attach_s, next.attach_s, CutType::kRemoval, region_.id,
                               params_.interval_margin, std::move(rule)));
  }

  const PlantGraph& graph_;
  const GraphRegion& region_;
  const SpurPruningParams& params_;
  const std::string threshold_;
  std::vector<Cut> cuts_;
};

}  // namespace

void SpurPruningParams::Validate() const {
  auto fail = [](const std::string& m) { throw InputError(m); };
  if (!(std::isfinite(thickness_threshold) && thickness_threshold > 0))
    fail("thickness_threshold (" + FormatDouble(thickness_threshold) + ") must be a positive length (m)");
  if (spur_nodes < 1) fail("spur_nodes (" + std::to_string(spur_nodes) + ") must be at least 1");
  if (base_bud_nodes < 1) fail("base_bud_nodes (" + std::to_string(base_bud_nodes) + ") must be at least 1");
  if (base_bud_nodes > spur_nodes)
    fail("base_bud_nodes (" + std::to_string(base_bud_nodes) + ") must not exceed spur_nodes (" +
         std::to_string(spur_nodes) + ")");
  if (!(interval_margin >= 0 && interval_margin < 0.5))
    fail("interval_margin (" + FormatDouble(interval_margin) + ") must be in [0, 0.5)");
}

double MeanBasalDiameter(const GraphOrgan& organ, double span) {
  const auto& s = organ.axis.arc_lengths();
  if (organ.radius.empty()) return 0.0;
  if (organ.radius.size() != s.size() || organ.axis.empty() || span <= 0 || organ.axis.length() <= 0)
    return 2.0 * organ.radius.front();
  const double end = std::min(span, organ.axis.length());
  // Radius is linear per segment, so the trapezoid rule is exact.
  double integral = 0.0;
  for (size_t i = 0; i + 1 < s.size() && s[i] < end; ++i) {
    const double b = std::min(s[i + 1], end);
    if (b <= s[i]) continue;
    const double rb = organ.axis.Interpolate(organ.radius, b);
    integral += 0.5 * (organ.radius[i] + rb) * (b - s[i]);
  }
  return 2.0 * integral / end;
}

std::vector<Cut> PruneSpurRegion(const PlantGraph& graph, const GraphRegion& region,
                                 const SpurPruningParams& params) {
  RegionPruner pruner(graph, region, params);
  pruner.Apply(region.canes, "");
  return pruner.TakeCuts();
}

std::vector<Cut> PruneSpurRegions(const PlantGraph& graph, const SpurPruningParams& params) {
  params.Validate();
  std::vector<Cut> cuts;
  for (const auto& region : graph.regions) {
    for (auto& cut : PruneSpurRegion(graph, region, params)) {
      cut.id = int(cuts.size());
      cuts.push_back(std::move(cut));
    }
  }
  return cuts;
}

}  // namespace pb::agronomy
