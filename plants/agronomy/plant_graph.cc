#include "plants/agronomy/plant_graph.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"

namespace pb::agronomy {
namespace {

constexpr std::array<std::pair<CutType, std::string_view>, 9> kCutTypeNames{{
    {CutType::kBaseBud, "base_bud"},
    {CutType::kSpur, "spur"},
    {CutType::kReplacement, "replacement"},
    {CutType::kRemoval, "removal"},
    {CutType::kPetiole, "petiole"},
    {CutType::kFutureSpur, "future_spur"},
    {CutType::kRemoveOneYear, "remove_one_year"},
    {CutType::kRemoveTwoYear, "remove_two_year"},
    {CutType::kRemoveDry, "remove_dry"},
}};

std::string CutTypeList() {
  std::string list;
  for (const auto& [type, name] : kCutTypeNames) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

}  // namespace

const GraphOrgan& PlantGraph::organ(int id) const {
  PB_CHECK(id >= 0 && size_t(id) < organs.size(),
           "organ id " + std::to_string(id) + " out of range (" + std::to_string(organs.size()) + " organs)");
  return organs[size_t(id)];
}

std::vector<int> PlantGraph::ChildrenOfClass(int id, SemanticClass cls) const {
  std::vector<int> out;
  for (int child : organ(id).children)
    if (organ(child).cls == cls) out.push_back(child);
  // `children` is already ordered when LinkChildren ran; sort anyway so a
  // hand-filled graph gets the same answer. Ties keep their id order.
  std::stable_sort(out.begin(), out.end(),
                   [&](int a, int b) { return organ(a).attach_s < organ(b).attach_s; });
  return out;
}

void PlantGraph::LinkChildren() {
  for (auto& o : organs) o.children.clear();
  for (const auto& o : organs) {
    if (o.parent < 0) continue;
    PB_CHECK(size_t(o.parent) < organs.size(),
             "organ " + std::to_string(o.id) + " has parent " + std::to_string(o.parent) + " out of range");
    organs[size_t(o.parent)].children.push_back(o.id);
  }
  for (auto& o : organs)
    std::stable_sort(o.children.begin(), o.children.end(),
                     [&](int a, int b) { return organs[size_t(a)].attach_s < organs[size_t(b)].attach_s; });
}

std::string_view CutTypeName(CutType t) {
  for (const auto& [type, name] : kCutTypeNames)
    if (type == t) return name;
  PB_CHECK(false, "unknown CutType " + std::to_string(int(t)));
  return "";
}

std::optional<CutType> CutTypeFromName(std::string_view name) {
  for (const auto& [type, n] : kCutTypeNames)
    if (n == name) return type;
  return std::nullopt;
}

Json CutToJson(const Cut& cut) {
  Json j = Json::object();
  j["id"] = cut.id;
  j["type"] = std::string(CutTypeName(cut.type));
  j["organ"] = cut.organ;
  j["region"] = cut.region;
  j["position"] = Vec3ToJson(cut.position);
  j["axis"] = Vec3ToJson(cut.axis);
  j["diameter"] = cut.diameter;
  j["s"] = cut.s;
  j["valid_s"] = Json::array({cut.valid_s0, cut.valid_s1});
  j["rule"] = cut.rule;
  // Pepper petiole cuts carry their rank; grapevine cuts leave both out.
  if (cut.rank != 0 || cut.lowest) {
    j["rank"] = cut.rank;
    j["lowest"] = cut.lowest;
  }
  return j;
}

Cut CutFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(WherePrefix(where) + "expected a cut object, got " + j.dump());
  Cut cut;
  cut.id = int(JsonInt(j, "id", where));
  const std::string type = JsonString(j, "type", where);
  const auto parsed = CutTypeFromName(type);
  if (!parsed)
    throw InputError(WherePrefix(where) + "field 'type' = '" + type +
                     "': unknown cut type, expected one of: " + CutTypeList());
  cut.type = *parsed;
  cut.organ = int(JsonInt(j, "organ", where));
  cut.region = int(JsonInt(j, "region", where));
  cut.position = JsonVec3(j, "position", where);
  cut.axis = JsonVec3(j, "axis", where);
  cut.diameter = JsonNumber(j, "diameter", where);
  if (cut.diameter < 0)
    throw InputError(WherePrefix(where) + "field 'diameter' must not be negative, got " +
                     JsonField(j, "diameter", where).dump());
  cut.s = JsonNumber(j, "s", where);
  const Json& valid = JsonField(j, "valid_s", where);
  const bool pair_ok = valid.is_array() && valid.size() == 2 && valid[0].is_number() &&
                       valid[1].is_number() && std::isfinite(valid[0].get<double>()) &&
                       std::isfinite(valid[1].get<double>());
  if (!pair_ok || valid[0].get<double>() > valid[1].get<double>())
    throw InputError(WherePrefix(where) + "field 'valid_s' must be [s0, s1] with s0 <= s1, got " + valid.dump());
  cut.valid_s0 = valid[0].get<double>();
  cut.valid_s1 = valid[1].get<double>();
  cut.rule = JsonString(j, "rule", where);
  if (j.contains("rank")) cut.rank = int(JsonInt(j, "rank", where));
  if (j.contains("lowest")) cut.lowest = JsonBool(j, "lowest", where);
  return cut;
}

Json CutsToJson(const std::vector<Cut>& cuts) {
  Json a = Json::array();
  for (const auto& c : cuts) a.push_back(CutToJson(c));
  return a;
}

std::vector<Cut> CutsFromJson(const Json& array, const std::string& where) {
  if (!array.is_array()) throw InputError(WherePrefix(where) + "expected an array of cuts");
  std::vector<Cut> cuts;
  cuts.reserve(array.size());
  for (size_t i = 0; i < array.size(); ++i)
    cuts.push_back(CutFromJson(array[i], WherePrefix(where) + "cut " + std::to_string(i)));
  return cuts;
}

}  // namespace pb::agronomy
