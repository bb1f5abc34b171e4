#include "core/classes.h"

#include <string>

namespace pb {
namespace {

struct ClassInfo {
  SemanticClass cls;
  std::string_view name;
  std::array<uint8_t, 3> color;
};

constexpr std::array<ClassInfo, kNumClasses + 1> kTable{{
    {SemanticClass::kBackground, "background", {0, 0, 0}},
    {SemanticClass::kTrunk, "trunk", {120, 72, 40}},
    {SemanticClass::kCordon, "cordon", {170, 100, 50}},
    {SemanticClass::kArm, "arm", {200, 140, 60}},
    {SemanticClass::kSpur, "spur", {230, 60, 40}},
    {SemanticClass::kCane, "cane", {240, 200, 60}},
    {SemanticClass::kNode, "node", {60, 200, 230}},
    {SemanticClass::kWire, "wire", {160, 160, 170}},
    {SemanticClass::kPost, "post", {100, 100, 100}},
    {SemanticClass::kStem, "stem", {40, 140, 40}},
    {SemanticClass::kPetiole, "petiole", {150, 220, 60}},
    {SemanticClass::kLeaf, "leaf", {20, 200, 90}},
    {SemanticClass::kFruit, "fruit", {220, 30, 30}},
    {SemanticClass::kPot, "pot", {90, 60, 140}},
    {SemanticClass::kGround, "ground", {110, 90, 70}},
    {SemanticClass::kInvalid, "invalid", {255, 0, 255}},
}};

const ClassInfo* Find(SemanticClass c) {
  for (const auto& info : kTable)
    if (info.cls == c) return &info;
  return nullptr;
}

}  // namespace

std::string_view ClassName(SemanticClass c) {
  const ClassInfo* info = Find(c);
  return info ? info->name : "invalid";
}

std::optional<SemanticClass> ClassFromName(std::string_view name) {
  for (const auto& info : kTable)
    if (info.name == name) return info.cls;
  return std::nullopt;
}

bool IsPlantClass(SemanticClass c) {
  switch (c) {
    case SemanticClass::kTrunk:
    case SemanticClass::kCordon:
    case SemanticClass::kArm:
    case SemanticClass::kSpur:
    case SemanticClass::kCane:
    case SemanticClass::kNode:
    case SemanticClass::kStem:
    case SemanticClass::kPetiole:
    case SemanticClass::kLeaf:
    case SemanticClass::kFruit:
      return true;
    default:
      return false;
  }
}

std::array<uint8_t, 3> ClassColor(SemanticClass c) {
  const ClassInfo* info = Find(c);
  return info ? info->color : std::array<uint8_t, 3>{255, 0, 255};
}

SemanticClass FromPepperPaperLabel(int label) {
  switch (label) {
    case 0: return SemanticClass::kBackground;
    case 1: return SemanticClass::kStem;
    case 2: return SemanticClass::kPetiole;
    case 3: return SemanticClass::kLeaf;
    case 4: return SemanticClass::kFruit;
    default: return SemanticClass::kInvalid;
  }
}

SemanticClass FromVid2CutsLabel(std::string_view label) {
  if (label == "stem") return SemanticClass::kTrunk;
  if (label == "two-year-old wood") return SemanticClass::kSpur;
  if (label == "one-year-old wood") return SemanticClass::kCane;
  if (label == "node") return SemanticClass::kNode;
  if (label == "wire") return SemanticClass::kWire;
  if (label == "background") return SemanticClass::kBackground;
  return SemanticClass::kInvalid;
}

}  // namespace pb
