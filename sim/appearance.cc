#include "sim/appearance.h"

#include "core/classes.h"

namespace pb::sim {

LinearRgb ClassAlbedo(uint8_t cls) {
  switch (FromId(cls)) {
    case SemanticClass::kTrunk: return {0.36f, 0.27f, 0.20f};
    case SemanticClass::kCordon: return {0.40f, 0.30f, 0.22f};
    case SemanticClass::kArm: return {0.42f, 0.31f, 0.22f};
    case SemanticClass::kSpur: return {0.45f, 0.33f, 0.23f};
    case SemanticClass::kCane: return {0.58f, 0.42f, 0.27f};  // one-year wood is lighter
    case SemanticClass::kNode: return {0.50f, 0.36f, 0.24f};
    case SemanticClass::kWire: return {0.65f, 0.66f, 0.68f};  // galvanised steel
    case SemanticClass::kPost: return {0.45f, 0.40f, 0.33f};  // weathered timber
    case SemanticClass::kStem: return {0.30f, 0.55f, 0.25f};
    case SemanticClass::kPetiole: return {0.45f, 0.65f, 0.30f};
    case SemanticClass::kLeaf: return {0.20f, 0.50f, 0.18f};
    case SemanticClass::kFruit: return {0.75f, 0.12f, 0.10f};
    case SemanticClass::kPot: return {0.25f, 0.22f, 0.22f};
    case SemanticClass::kGround: return {0.42f, 0.36f, 0.28f};  // dry soil
    default: return {0.5f, 0.5f, 0.5f};
  }
}

Vec3f SunDirection() { return Vec3f(0.35f, 0.45f, 0.82f).normalized(); }

}  // namespace pb::sim
