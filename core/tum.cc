#include "core/tum.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "core/file_io.h"

namespace pb {
namespace {

// One non-comment line of a TUM file, split on whitespace.
struct Line {
  int number = 0;  // 1-based
  std::vector<std::string> fields;
};

std::vector<Line> ReadLines(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string s;
  for (int n = 1; std::getline(in, s); ++n) {
    std::istringstream words(s);
    Line line;
    line.number = n;
    for (std::string w; words >> w;) line.fields.push_back(w);
    if (line.fields.empty() || line.fields[0][0] == '#') continue;
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string Where(const std::filesystem::path& path, const Line& line) {
  return path.string() + ":" + std::to_string(line.number) + ": ";
}

double Number(const std::filesystem::path& path, const Line& line, size_t i, const char* name) {
  const std::string& w = line.fields[i];
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  if (end == w.c_str() || *end != '\0' || errno == ERANGE)
    throw InputError(Where(path, line) + name + " '" + w + "' is not a number");
  if (!std::isfinite(v)) throw InputError(Where(path, line) + name + " is " + w + ", not a finite number");
  return v;
}

void CheckFieldCount(const std::filesystem::path& path, const Line& line, size_t n,
                     const char* layout) {
  if (line.fields.size() != n)
    throw InputError(Where(path, line) + "expected " + std::to_string(n) + " fields (" + layout +
                     "), found " + std::to_string(line.fields.size()));
}

void CheckIncreasing(const std::filesystem::path& path, const Line& line, double t, bool first,
                     double previous) {
  if (first || t > previous) return;
  std::ostringstream os;
  os.precision(17);
  os << Where(path, line) << "timestamp " << t << " is not after the previous one (" << previous
     << "); timestamps must increase strictly";
  throw InputError(os.str());
}

// The shortest text that reads back to the same double: a dataset's poses
// on disk are the poses in memory, not a rounding of them.
std::string Shortest(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string Header(const std::string& comment) {
  std::string out;
  std::istringstream in(comment);
  for (std::string line; std::getline(in, line);) out += "# " + line + "\n";
  return out;
}

}  // namespace

std::vector<StampedPose> ReadTumPoses(const std::filesystem::path& path) {
  std::vector<StampedPose> poses;
  for (const Line& line : ReadLines(path)) {
    CheckFieldCount(path, line, 8, "t tx ty tz qx qy qz qw");
    StampedPose p;
    p.t = Number(path, line, 0, "timestamp");
    CheckIncreasing(path, line, p.t, poses.empty(), poses.empty() ? 0.0 : poses.back().t);
    const char* names[] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    double v[7];
    for (size_t i = 0; i < 7; ++i) v[i] = Number(path, line, i + 1, names[i]);
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kTumQuaternionTolerance)) {
      std::ostringstream os;
      os << Where(path, line) << "bad quaternion (qx qy qz qw) = (" << v[3] << " " << v[4] << " "
         << v[5] << " " << v[6] << "): norm " << norm << " is not 1 (tolerance "
         << kTumQuaternionTolerance << ")";
      throw InputError(os.str());
    }
    q.normalize();
    p.X_WC = Pose::Identity();
    p.X_WC.linear() = q.toRotationMatrix();
    p.X_WC.translation() = Vec3(v[0], v[1], v[2]);
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPath> ReadTumList(const std::filesystem::path& path) {
  std::vector<StampedPath> entries;
  for (const Line& line : ReadLines(path)) {
    CheckFieldCount(path, line, 2, "timestamp path");
    StampedPath e;
    e.t = Number(path, line, 0, "timestamp");
    CheckIncreasing(path, line, e.t, entries.empty(), entries.empty() ? 0.0 : entries.back().t);
    e.path = line.fields[1];
    entries.push_back(std::move(e));
  }
  return entries;
}

void WriteTumPoses(const std::filesystem::path& path, const std::vector<StampedPose>& poses,
                   const std::string& comment) {
  std::string out = Header(comment) + "# timestamp tx ty tz qx qy qz qw\n";
  char buf[32];
  for (const StampedPose& p : poses) {
    Eigen::Quaterniond q(p.X_WC.linear());
    q.normalize();
    // q and -q are the same rotation; one sign keeps files comparable.
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const Vec3 t = p.X_WC.translation();
    std::snprintf(buf, sizeof(buf), "%.6f", p.t);
    out += buf;
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      out += ' ';
      out += Shortest(v);
    }
    out += "\n";
  }
  WriteFileAtomic(path, out);
}

void WriteTumList(const std::filesystem::path& path, const std::vector<StampedPath>& entries,
                  const std::string& comment) {
  std::string out = Header(comment) + "# timestamp filename\n";
  char buf[64];
  for (const StampedPath& e : entries) {
    std::snprintf(buf, sizeof(buf), "%.6f ", e.t);
    out += buf + e.path + "\n";
  }
  WriteFileAtomic(path, out);
}

}  // namespace pb
