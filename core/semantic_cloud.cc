#include "core/semantic_cloud.h"

#include <cstring>
#include <string>

#include "core/file_io.h"

namespace pb {

void WriteSemanticPly(const std::filesystem::path& path, const SemanticCloud& cloud) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(cloud.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property uchar class\nproperty float prob\nproperty float node_prob\n"
      "property uchar secondary\nend_header\n";
  const size_t header = out.size();
  constexpr size_t kStride = 3 * 4 + 4 + 4 + 4 + 1;
  out.resize(header + cloud.size() * kStride);
  char* dst = out.data() + header;
  for (const auto& pt : cloud) {
    const auto c = ClassColor(FromId(pt.cls));
    std::memcpy(dst, pt.p.data(), 12);
    dst[12] = char(c[0]);
    dst[13] = char(c[1]);
    dst[14] = char(c[2]);
    dst[15] = char(pt.cls);
    std::memcpy(dst + 16, &pt.prob, 4);
    std::memcpy(dst + 20, &pt.node_prob, 4);
    dst[24] = char(pt.secondary);
    dst += kStride;
  }
  WriteFileAtomic(path, out);
}

}  // namespace pb
