// preview.png: a front and a side view of the vine coloured by class, with
// the cuts marked where they are.
#include "plants/preview.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/file_io.h"
#include "plants/grapevine.h"

namespace pb::plants {
namespace {

namespace fs = std::filesystem;

bool Near(const Rgb8& p, const std::array<uint8_t, 3>& c, int tol) {
  return std::abs(p.r - c[0]) <= tol && std::abs(p.g - c[1]) <= tol && std::abs(p.b - c[2]) <= tol;
}

// Whether a pixel of colour `c` lies within `radius` px of (u, v).
bool ColourNear(const RgbImage& img, const Eigen::Vector2d& at, int radius, const std::array<uint8_t, 3>& c) {
  for (int dv = -radius; dv <= radius; ++dv)
    for (int du = -radius; du <= radius; ++du) {
      const int u = int(at.x()) + du, v = int(at.y()) + dv;
      if (img.contains(u, v) && Near(img.at(u, v), c, 40)) return true;
    }
  return false;
}

void ExpectCutsMarkedInBothViews(const PlantModel& plant) {
  PreviewLayout layout;
  const RgbImage img = RenderPreview(plant, 900, &layout);
  ASSERT_GT(img.width, 300);
  ASSERT_GT(img.height, 900);
  int marked[2] = {0, 0};
  for (const auto& cut : plant.cuts)
    for (int view = 0; view < 2; ++view) {
      const Eigen::Vector2d at = layout.Project(cut.position, view);
      EXPECT_TRUE(img.contains(int(at.x()), int(at.y())));
      marked[view] += ColourNear(img, at, 14, CutColor(cut.type));
    }
  // Markers overlap where cuts crowd (the side view); most stay visible.
  EXPECT_EQ(marked[0], int(plant.cuts.size()));
  EXPECT_GE(marked[1], int(0.8 * plant.cuts.size()));
  // The trunk's foot sits at the ground line of the front view, in trunk colour nearby.
  const Eigen::Vector2d foot =
      layout.Project(Vec3(plant.organs[0].skeleton.front().head<3>()) + Vec3(0, 0, 0.1), 0);
  EXPECT_TRUE(ColourNear(img, foot, 3, ClassColor(SemanticClass::kTrunk)));
}

TEST(Preview, MarksEveryCutOnASpurCordonVine) {
  GrapevineParams p;
  ExpectCutsMarkedInBothViews(GrowGrapevine(p, {}, 3));
}

TEST(Preview, MarksEveryCutOnACanePrunedVine) {
  GrapevineParams p;
  p.ApplyPreset("field_cane_pruned");
  ExpectCutsMarkedInBothViews(GrowGrapevine(p, {}, 5));
}

TEST(Preview, PngIsWrittenAndDeterministic) {
  const fs::path dir = fs::temp_directory_path() / ("pb_preview_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const PlantModel vine = GrowGrapevine({}, {}, 7);
  WritePreviewPng(dir / "a.png", vine);
  WritePreviewPng(dir / "b.png", vine);
  const std::string a = ReadTextFile(dir / "a.png");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a.substr(1, 3), "PNG");
  EXPECT_EQ(a, ReadTextFile(dir / "b.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pb::plants
