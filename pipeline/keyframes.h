// Keyframe selection of Vid2Cuts (vid2cuts-grapevine-ar sec. IV-A): the
// frames of a scan are split into sectors; in each sector the frames with
// enough foreground and some trunk in the predicted segmentation qualify
// (its property 3), and of those the sharpest by the variance of the
// Laplacian of the image (property 4) are kept.
//
// Decisions where the paper is silent or where we differ:
//  - Sectors are equal shares of the frame index, as the paper writes ("the
//    sector size is determined based on the total number of video frames"),
//    not of path length along the reported positions: its sectors follow the
//    recording pattern in time (a zigzag sweeps back and forth, so path
//    length would mix sweeps), and the index needs no pose, which a
//    monocular video has only after SfM. Frame i of n is in sector
//    floor(i * sectors / n).
//  - Foreground is the share of all pixels whose predicted class is a plant
//    organ (IsPlantClass). The paper removes "background" without listing
//    what it keeps; wires and posts are not counted here, so a view filled
//    by the trellis does not pass as informative.
//  - "Some stem": at least min_trunk_px pixels predicted trunk (the paper's
//    stem, core/classes.h) or pepper stem; the paper excludes frames with no
//    stem pixel at all, i.e. 1.
//  - The variance of the Laplacian is taken over the whole grey image
//    (OpenCV's 3x3 aperture), as in the blur measure the paper cites.
//  - The paper keeps a varying number of frames per sector (min_n..max_n,
//    by an adaptive variance threshold whose values it does not give); here
//    each sector keeps its frames_per_sector sharpest qualifying frames.
//    Equal sharpness is broken by the lower frame index.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/sensor_stream.h"

namespace pb::pipeline {

struct KeyframeParams {
  int sectors = 4;                     // the paper's N
  double min_foreground_share = 0.30;  // of all pixels, plant classes
  int min_trunk_px = 1;                // "some stem": fewest trunk/stem pixels
  int frames_per_sector = 1;           // sharpest qualifying frames kept per sector

  template <class A>
  void Visit(A& a) {
    a("sectors", sectors, "equal shares of the frame index the scan is split into", Range{1, 1000});
    a("min_foreground_share", min_foreground_share,
      "fewest plant-class pixels of a keyframe, as a share of the image", Range{0.0, 1.0});
    a("min_trunk_px", min_trunk_px, "fewest trunk (or stem) pixels of a keyframe; 0: no trunk needed",
      Range{0, 100000000});
    a("frames_per_sector", frames_per_sector, "sharpest qualifying frames kept per sector",
      Range{1, 100000});
  }
};

// What the selection saw in one frame (diagnostics).
struct KeyframeScore {
  int sector = 0;
  double foreground_share = 0;  // plant-class pixels / all pixels
  int trunk_px = 0;             // trunk and stem pixels
  double sharpness = 0;         // variance of the Laplacian of the grey image (grey levels^2)
  bool qualifies = false;       // enough foreground and trunk
};

struct KeyframeSelection {
  std::vector<int> keyframes;        // frame indices, ascending; none from a sector where nothing qualifies
  std::vector<KeyframeScore> frames;  // per frame of the stream
};

// Variance of the Laplacian of the grey image: lower is blurrier.
double LaplacianVariance(const RgbImage& rgb);

// Throws InputError when a frame has no RGB image or its segmentation is of
// another size.
KeyframeSelection SelectKeyframes(const SensorStream& stream, const KeyframeParams& params);

}  // namespace pb::pipeline
