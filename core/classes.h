// The semantic class table of DESIGN.md section 3, shared by ground truth and
// predictions, and the mappings to each paper's own label set.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pb {

enum class SemanticClass : uint8_t {
  kBackground = 0,
  kTrunk = 1,
  kCordon = 2,
  kArm = 3,
  kSpur = 4,
  kCane = 5,
  kNode = 6,  // grapevine node with its bud
  kWire = 7,
  kPost = 8,
  kStem = 9,  // pepper main and side stems
  kPetiole = 10,
  kLeaf = 11,
  kFruit = 12,
  kPot = 13,
  kGround = 14,
  kInvalid = 255,
};

inline constexpr int kNumClasses = 15;  // ids 0..14; 255 is "invalid"

std::string_view ClassName(SemanticClass c);
// Parses a class name of the table ("cane", "node", ...); nullopt if unknown.
std::optional<SemanticClass> ClassFromName(std::string_view name);
// True for the organs of a plant (grapevine wood and nodes, pepper organs).
bool IsPlantClass(SemanticClass c);
// Display colour (sRGB) used in previews, PLY files and label images.
std::array<uint8_t, 3> ClassColor(SemanticClass c);

inline uint8_t ToId(SemanticClass c) { return static_cast<uint8_t>(c); }
inline SemanticClass FromId(uint8_t id) { return static_cast<SemanticClass>(id); }

// Label sets of the papers, mapped onto the table:
//  - pepper-pruning-points-3d: 0 other -> background, 1 stem -> stem,
//    2 petiole -> petiole, 3 leaf -> leaf, 4 fruit -> fruit.
//  - grapevine-winter-pruning-2d-3d (5-class network): cordon, arm, spur,
//    cane, node map one to one.
//  - vid2cuts-grapevine-ar: stem -> trunk, two-year-old wood -> spur (and arm
//    for older wood), one-year-old wood -> cane, node -> node, wire -> wire.
SemanticClass FromPepperPaperLabel(int label);
SemanticClass FromVid2CutsLabel(std::string_view label);

// Vid2Cuts' secondary classes (cut wounds, dry wood, buds): labels a network
// gives on top of the primary class of a pixel, so a pixel can be cane and
// bud at once. Stored as bit flags (the dataset's secondary/ images, a fused
// point's `secondary`).
enum SecondaryFlag : uint8_t {
  kSecondaryWound = 1,  // an old cut wound (the flat end of pruned wood)
  kSecondaryDry = 2,    // dry (dead) wood
  kSecondaryBud = 4,    // a bud, basal or on a count node
};

}  // namespace pb
