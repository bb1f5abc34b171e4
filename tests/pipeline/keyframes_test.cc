// Vid2Cuts keyframe selection on a hand-made sequence: textured frames, some
// box-blurred, some with too little foreground or no trunk.
#include "pipeline/keyframes.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "core/classes.h"

namespace pb::pipeline {
namespace {

constexpr int kW = 64, kH = 48;

// Deterministic per-pixel noise texture of grey levels 0..amplitude.
RgbImage Texture(int amplitude, uint32_t seed) {
  RgbImage img(kW, kH);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      uint32_t h = uint32_t(u) * 73856093u ^ uint32_t(v) * 19349663u ^ seed * 83492791u;
      h ^= h >> 13;
      h *= 0x5bd1e995u;
      h ^= h >> 15;
      const uint8_t g = uint8_t(h % uint32_t(amplitude + 1));
      img.at(u, v) = {g, g, g};
    }
  return img;
}

// (2r + 1)^2 box blur, clamped at the borders.
RgbImage BoxBlur(const RgbImage& in, int r) {
  RgbImage out(in.width, in.height);
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      int sum = 0, n = 0;
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du)
          if (in.contains(u + du, v + dv)) {
            sum += in.at(u + du, v + dv).r;
            ++n;
          }
      const uint8_t g = uint8_t(sum / n);
      out.at(u, v) = {g, g, g};
    }
  return out;
}

// Labels: cane in the first `plant_cols` columns (of 64), of which the last
// `trunk_cols` are trunk; background elsewhere.
LabelImage Labels(int plant_cols, int trunk_cols) {
  LabelImage labels(kW, kH, ToId(SemanticClass::kBackground));
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < plant_cols; ++u)
      labels.at(u, v) = ToId(u >= plant_cols - trunk_cols ? SemanticClass::kTrunk : SemanticClass::kCane);
  return labels;
}

SensorFrame Frame(RgbImage rgb, LabelImage labels) {
  SensorFrame f;
  f.rgb = std::move(rgb);
  f.segmentation = std::move(labels);
  f.depth = DepthImage(kW, kH, 0.5f);
  f.confidence = ConfidenceImage(kW, kH, 255);
  return f;
}

// Twelve frames, three per sector (min_trunk_px 50; a qualifying label image
// is half plant with 96 trunk pixels):
//  sector 0: 0 sharpest but 20 % foreground; 1 blurred; 2 sharp  -> 2
//  sector 1: 3 sharp; 4 blurred; 5 sharpest but no trunk         -> 3
//  sector 2: 6 sharp, no trunk; 7 sharp, 20 % foreground;
//            8 blurred, 48 trunk pixels                          -> none
//  sector 3: 9 blurred twice; 10 blurred once; 11 sharp, 20 %    -> 10
SensorStream MakeSequence() {
  const LabelImage good = Labels(32, 2), small = Labels(13, 2), no_trunk = Labels(32, 0),
                   thin_trunk = Labels(32, 1);
  SensorStream s;
  s.camera.width = kW;
  s.camera.height = kH;
  auto add = [&](RgbImage rgb, const LabelImage& labels) { s.frames.push_back(Frame(std::move(rgb), labels)); };
  add(Texture(255, 0), small);
  add(BoxBlur(Texture(160, 1), 2), good);
  add(Texture(160, 2), good);
  add(Texture(160, 3), good);
  add(BoxBlur(Texture(160, 4), 2), good);
  add(Texture(255, 5), no_trunk);
  add(Texture(160, 6), no_trunk);
  add(Texture(160, 7), small);
  add(BoxBlur(Texture(160, 8), 1), thin_trunk);
  add(BoxBlur(BoxBlur(Texture(160, 9), 2), 2), good);
  add(BoxBlur(Texture(160, 10), 1), good);
  add(Texture(160, 11), small);
  return s;
}

KeyframeParams TestParams() {
  KeyframeParams p;
  p.min_trunk_px = 50;
  return p;
}

TEST(Keyframes, PicksTheSharpestQualifyingFramePerSector) {
  const KeyframeSelection sel = SelectKeyframes(MakeSequence(), TestParams());
  EXPECT_EQ(sel.keyframes, (std::vector<int>{2, 3, 10}));
  ASSERT_EQ(sel.frames.size(), 12u);
  const bool qualifies[12] = {false, true, true, true, true, false, false, false, false, true, true, false};
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(sel.frames[i].sector, i / 3) << "frame " << i;
    EXPECT_EQ(sel.frames[i].qualifies, qualifies[i]) << "frame " << i;
  }
  EXPECT_DOUBLE_EQ(sel.frames[2].foreground_share, 0.5);
  EXPECT_NEAR(sel.frames[0].foreground_share, 13.0 / 64.0, 1e-12);
  EXPECT_EQ(sel.frames[2].trunk_px, 96);
  EXPECT_EQ(sel.frames[8].trunk_px, 48);
  // Blur lowers the measure, more blur lowers it more.
  EXPECT_LT(sel.frames[1].sharpness, 0.2 * sel.frames[2].sharpness);
  EXPECT_LT(sel.frames[9].sharpness, sel.frames[10].sharpness);
  EXPECT_GT(sel.frames[0].sharpness, sel.frames[2].sharpness);
}

TEST(Keyframes, SectorWithoutQualifyingFrameGivesNone) {
  SensorStream s = MakeSequence();
  KeyframeParams p = TestParams();
  p.min_foreground_share = 0.6;  // no frame has more than half its pixels plant
  EXPECT_TRUE(SelectKeyframes(s, p).keyframes.empty());
  // Default: any trunk pixel is "some stem", so frame 8 now qualifies.
  EXPECT_EQ(SelectKeyframes(s, KeyframeParams{}).keyframes, (std::vector<int>{2, 3, 8, 10}));
}

TEST(Keyframes, SameInputSameSelection) {
  const SensorStream s = MakeSequence();
  const KeyframeSelection a = SelectKeyframes(s, TestParams());
  const KeyframeSelection b = SelectKeyframes(s, TestParams());
  EXPECT_EQ(a.keyframes, b.keyframes);
  for (size_t i = 0; i < a.frames.size(); ++i) EXPECT_EQ(a.frames[i].sharpness, b.frames[i].sharpness);
}

TEST(Keyframes, SectorsAreEqualSharesOfTheFrameIndex) {
  SensorStream s;
  s.camera.width = kW;
  s.camera.height = kH;
  for (int i = 0; i < 10; ++i) s.frames.push_back(Frame(Texture(160, 0), Labels(32, 2)));
  KeyframeParams p;
  p.frames_per_sector = 2;
  const KeyframeSelection sel = SelectKeyframes(s, p);
  const int sector[10] = {0, 0, 0, 1, 1, 2, 2, 2, 3, 3};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sel.frames[i].sector, sector[i]) << "frame " << i;
  // Equally sharp frames: the lower indices of each sector.
  EXPECT_EQ(sel.keyframes, (std::vector<int>{0, 1, 3, 4, 5, 6, 8, 9}));
}

TEST(Keyframes, FrameWithoutRgbIsAnInputError) {
  SensorStream s = MakeSequence();
  s.frames[4].rgb = RgbImage();
  EXPECT_THROW(SelectKeyframes(s, TestParams()), InputError);
}

TEST(Keyframes, ParamsOutOfRangeNameTheKey) {
  try {
    ReadConfigNode<KeyframeParams>(YAML::Load("min_foreground_share: 1.5"), "test.yaml", "keyframes");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframes.min_foreground_share"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pb::pipeline
