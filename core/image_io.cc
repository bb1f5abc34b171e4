#include "core/image_io.h"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/file_io.h"

namespace pb {
namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::string DescribeFormat(const cv::Mat& m) {
  const int depth = m.depth();
  const std::string bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : "non-integer";
  return bits + " " + std::to_string(m.channels()) + "-channel";
}

// Encodes to memory and writes atomically, so that a crash never leaves a
// truncated PNG that a later reader would have to reject.
void Encode(const std::filesystem::path& path, const cv::Mat& m) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(".png", m, bytes);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot encode PNG: " + e.what());
  }
  if (!ok) throw InputError(path.string() + ": cannot encode PNG");
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

// Decodes a whole PNG file. libpng accepts some truncated files and returns
// a partly black image, so the signature and the closing IEND chunk are
// checked first.
cv::Mat Decode(const std::filesystem::path& path) {
  const std::string bytes = ReadTextFile(path);  // InputError when missing
  const std::string name = path.string();
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kPngSignature, 8) != 0)
    throw InputError(name + ": not a PNG file (bad signature)");
  static const char kIend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D'};
  if (bytes.size() < 8 + 12 || std::memcmp(bytes.data() + bytes.size() - 12, kIend, 8) != 0)
    throw InputError(name + ": corrupt PNG (truncated: no IEND chunk at the end)");
  cv::Mat m;
  try {
    const cv::Mat buffer(1, int(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    m = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(name + ": corrupt PNG: " + e.what());
  }
  if (m.empty()) throw InputError(name + ": corrupt PNG (cannot decode the image data)");
  return m;
}

void Expect(const std::filesystem::path& path, const cv::Mat& m, int depth, int channels,
            const char* wanted /* with its article */) {
  if (m.depth() != depth || m.channels() != channels)
    throw InputError(path.string() + ": expected " + wanted + " PNG, found " + DescribeFormat(m));
}

template <class T>
Image<T> CopyOut(const cv::Mat& m) {
  Image<T> image(m.cols, m.rows);
  for (int v = 0; v < m.rows; ++v)
    std::memcpy(&image.data[size_t(v) * m.cols], m.ptr<T>(v), size_t(m.cols) * sizeof(T));
  return image;
}

}  // namespace

void WritePng(const std::filesystem::path& path, const Image<uint8_t>& image) {
  PB_CHECK(image.data.size() == size_t(image.width) * image.height, "image size");
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data.data()));
  Encode(path, m);
}

void WritePng(const std::filesystem::path& path, const Image<uint16_t>& image) {
  PB_CHECK(image.data.size() == size_t(image.width) * image.height, "image size");
  const cv::Mat m(image.height, image.width, CV_16UC1, const_cast<uint16_t*>(image.data.data()));
  Encode(path, m);
}

void WritePng(const std::filesystem::path& path, const RgbImage& image) {
  PB_CHECK(image.data.size() == size_t(image.width) * image.height, "image size");
  // OpenCV stores colour as BGR.
  cv::Mat m(image.height, image.width, CV_8UC3);
  for (int v = 0; v < image.height; ++v) {
    auto* row = m.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image.width; ++u) {
      const Rgb8& c = image.at(u, v);
      row[u] = cv::Vec3b(c.b, c.g, c.r);
    }
  }
  Encode(path, m);
}

Image<uint8_t> ReadPngGray8(const std::filesystem::path& path) {
  const cv::Mat m = Decode(path);
  Expect(path, m, CV_8U, 1, "an 8-bit single-channel");
  return CopyOut<uint8_t>(m);
}

Image<uint16_t> ReadPngGray16(const std::filesystem::path& path) {
  const cv::Mat m = Decode(path);
  Expect(path, m, CV_16U, 1, "a 16-bit single-channel");
  return CopyOut<uint16_t>(m);
}

RgbImage ReadPngRgb8(const std::filesystem::path& path) {
  const cv::Mat m = Decode(path);
  // Recording tools also write RGBA; the alpha channel carries nothing here.
  if (m.depth() != CV_8U || (m.channels() != 3 && m.channels() != 4))
    throw InputError(path.string() + ": expected an 8-bit RGB PNG, found " + DescribeFormat(m));
  RgbImage image(m.cols, m.rows);
  const int step = m.channels();
  for (int v = 0; v < m.rows; ++v) {
    const uint8_t* row = m.ptr<uint8_t>(v);
    for (int u = 0; u < m.cols; ++u) {
      const uint8_t* p = row + size_t(u) * step;
      image.at(u, v) = Rgb8{p[2], p[1], p[0]};
    }
  }
  return image;
}

Image<uint16_t> EncodeDepth(const DepthImage& depth, double scale) {
  PB_CHECK(scale > 0, "depth scale must be positive");
  Image<uint16_t> units(depth.width, depth.height, 0);
  for (size_t i = 0; i < depth.data.size(); ++i) {
    const double z = depth.data[i];
    if (!(z > 0.0) || !std::isfinite(z)) continue;
    const double q = std::round(z * scale);
    if (q >= 1.0 && q <= 65535.0) units.data[i] = uint16_t(q);
  }
  return units;
}

DepthImage DecodeDepth(const Image<uint16_t>& units, double scale) {
  PB_CHECK(scale > 0, "depth scale must be positive");
  DepthImage depth(units.width, units.height, 0.0f);
  for (size_t i = 0; i < units.data.size(); ++i) depth.data[i] = float(units.data[i] / scale);
  return depth;
}

}  // namespace pb
