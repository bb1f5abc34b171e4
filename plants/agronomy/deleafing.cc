#include "plants/agronomy/deleafing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace pb::agronomy {
namespace {

std::string Metres(double m) { return FormatDouble(std::round(m * 1e3) / 1e3) + " m"; }

// Height of the stem base: the lowest first axis point of the stem organs.
double StemBase(const PlantGraph& graph) {
  double base = std::numeric_limits<double>::infinity();
  for (const auto& o : graph.organs)
    if (o.cls == SemanticClass::kStem && !o.axis.points().empty())
      base = std::min(base, o.axis.points().front().z());
  return base;
}

// Height of the lowest fruit of at least `min_diameter`; +inf when none.
double LowestFruit(const PlantGraph& graph, double min_diameter) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& o : graph.organs)
    if (o.cls == SemanticClass::kFruit && o.diameter >= min_diameter) z = std::min(z, o.position.z());
  return z;
}

}  // namespace

void DeleafingParams::Validate() const {
  auto fail = [](const std::string& m) { throw InputError(m); };
  if (policy != "all" && policy != "lowest_k" && policy != "below_height" && policy != "below_lowest_fruit")
    fail("policy '" + policy + "' is unknown; valid: all, lowest_k, below_height, below_lowest_fruit");
  if (k < 1) fail("k (" + std::to_string(k) + ") must be at least 1");
  if (!(std::isfinite(height) && height >= 0)) fail("height (" + FormatDouble(height) + ") must be >= 0 (m)");
  if (!(stem_clearance >= 0)) fail("stem_clearance (" + FormatDouble(stem_clearance) + ") must be >= 0 (m)");
  if (!(interval_length > 0))
    fail("interval_length (" + FormatDouble(interval_length) + ") must be a positive length (m)");
  if (!(max_axis_distance > stem_clearance))
    fail("max_axis_distance (" + FormatDouble(max_axis_distance) + ") must exceed stem_clearance (" +
         FormatDouble(stem_clearance) + ")");
}

std::vector<PetioleAttachment> RankPetioles(const PlantGraph& graph) {
  std::vector<PetioleAttachment> out;
  for (const auto& o : graph.organs) {
    if (o.cls != SemanticClass::kPetiole || o.parent < 0 || o.axis.empty()) continue;
    const GraphOrgan& stem = graph.organ(o.parent);
    if (stem.cls != SemanticClass::kStem) continue;
    PetioleAttachment a;
    a.petiole = o.id;
    a.stem = stem.id;
    a.height = o.axis.points().front().z();
    if (stem.radius.size() == stem.axis.points().size() && !stem.axis.empty())
      a.stem_radius = stem.axis.Interpolate(stem.radius, o.attach_s);
    else
      a.stem_radius = 0.5 * stem.diameter;
    const double sine = stem.axis.empty()
                            ? 1.0
                            : o.axis.TangentAt(0.0).cross(stem.axis.TangentAt(o.attach_s)).norm();
    a.surface_s = a.stem_radius / std::max(sine, 0.5);
    out.push_back(a);
  }
  std::sort(out.begin(), out.end(), [](const PetioleAttachment& a, const PetioleAttachment& b) {
    return a.height != b.height ? a.height < b.height : a.petiole < b.petiole;
  });
  for (size_t i = 0; i < out.size(); ++i) out[i].rank = int(i) + 1;
  return out;
}

std::vector<Cut> DeleafPetioles(const PlantGraph& graph, const DeleafingParams& params) {
  params.Validate();
  const std::vector<PetioleAttachment> ranked = RankPetioles(graph);
  double limit = std::numeric_limits<double>::infinity();  // attachment height the policy cuts below
  std::string why;
  if (params.policy == "all") {
    why = "every petiole";
  } else if (params.policy == "lowest_k") {
    why = "lowest " + std::to_string(params.k) + (params.k == 1 ? " petiole" : " petioles");
  } else if (params.policy == "below_height") {
    limit = StemBase(graph) + params.height;
    why = "attached below " + Metres(params.height) + " above the stem base";
  } else {
    limit = LowestFruit(graph, params.min_fruit_diameter);
    if (std::isinf(limit)) return {};  // no fruit yet: nothing is below it
    why = "attached below the lowest fruit";
  }
  std::vector<Cut> cuts;
  for (const PetioleAttachment& a : ranked) {
    if (params.policy == "lowest_k" && a.rank > params.k) break;
    if (!(a.height < limit)) break;  // ranked by height: none above follows
    const GraphOrgan& petiole = graph.organ(a.petiole);
    const double s0 = a.surface_s + params.stem_clearance;
    const double s1 =
        std::min({s0 + params.interval_length, params.max_axis_distance, petiole.axis.length()});
    if (!(s1 > s0)) continue;
    Cut cut;
    cut.type = CutType::kPetiole;
    cut.organ = petiole.id;
    cut.valid_s0 = s0;
    cut.valid_s1 = s1;
    cut.s = 0.5 * (s0 + s1);
    cut.position = petiole.axis.PointAt(cut.s);
    cut.axis = petiole.axis.TangentAt(cut.s);
    cut.diameter = petiole.radius.size() == petiole.axis.points().size()
                       ? 2.0 * petiole.axis.Interpolate(petiole.radius, cut.s)
                       : petiole.diameter;
    cut.rank = a.rank;
    cut.lowest = a.rank == 1;
    cut.rule = why + ": petiole " + std::to_string(a.rank) + " from the bottom";
    cut.id = int(cuts.size());
    cuts.push_back(std::move(cut));
  }
  return cuts;
}

}  // namespace pb::agronomy
