// PNG reading and writing of our images (OpenCV imgcodecs stays inside
// image_io.cc). Writes are atomic; every read failure is an InputError that
// names the file and says what is wrong with it.
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/image.h"

namespace pb {

// The TUM RGB-D depth convention: 16-bit PNG, metres * 5000, 0 = no data.
inline constexpr double kTumDepthScale = 5000.0;

void WritePng(const std::filesystem::path& path, const Image<uint8_t>& image);
void WritePng(const std::filesystem::path& path, const Image<uint16_t>& image);
void WritePng(const std::filesystem::path& path, const RgbImage& image);

// Each reader demands its exact pixel format (an 8-bit file where 16-bit
// depth is expected is an error, not a silent conversion).
Image<uint8_t> ReadPngGray8(const std::filesystem::path& path);
Image<uint16_t> ReadPngGray16(const std::filesystem::path& path);
RgbImage ReadPngRgb8(const std::filesystem::path& path);

// Depth in metres <-> 16-bit units of 1/scale m, rounded to the nearest unit.
// Values that do not fit 16 bits, and non-finite or non-positive ones,
// become 0 (no data) rather than a wrong, clamped depth.
Image<uint16_t> EncodeDepth(const DepthImage& depth, double scale = kTumDepthScale);
DepthImage DecodeDepth(const Image<uint16_t>& units, double scale = kTumDepthScale);

}  // namespace pb
