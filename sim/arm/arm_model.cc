#include "sim/arm/arm_model.h"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace pb::sim {
namespace {

constexpr double kPi = std::numbers::pi;

struct Vec3d {
  double x, y, z;
};

// A serial chain: frames[k] is joint k+1's frame in link k (link 0 is the
// base; translation and MJCF quaternion w x y z), the last entry the flange
// in the last link; limits[k] joint k+1's symmetric range (0: continuous);
// radius and mass per link, base first.
struct Chain {
  struct Frame {
    Vec3d pos;
    std::array<double, 4> quat;
  };
  std::vector<Frame> frames;
  std::vector<double> limits;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> home;  // the first IK start, away from singularities
};

// Quaternion (w x y z) of URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
std::array<double, 4> QuatRpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

double Deg(double d) { return d * kPi / 180.0; }

// The Gen3 joint table (REFERENCE.md section 3, from ros_kortex); J1, J3,
// J5 and J7 turn without limit.
Chain Gen3Chain() {
  Chain c;
  c.frames = {
      {{0, 0, 0.15643}, QuatRpy(kPi, 0, 0)},
      {{0, 0.005375, -0.12838}, QuatRpy(kPi / 2, 0, 0)},
      {{0, -0.21038, -0.006375}, QuatRpy(-kPi / 2, 0, 0)},
      {{0, 0.006375, -0.21038}, QuatRpy(kPi / 2, 0, 0)},
      {{0, -0.20843, -0.006375}, QuatRpy(-kPi / 2, 0, 0)},
      {{0, 0.00017505, -0.10593}, QuatRpy(kPi / 2, 0, 0)},
      {{0, -0.10593, -0.00017505}, QuatRpy(-kPi / 2, 0, 0)},
      {{0, 0, -0.061525}, QuatRpy(kPi, 0, 0)},
  };
  c.limits = {0, Deg(128.9), 0, Deg(147.8), 0, Deg(120.3), 0};
  c.radius = {0.05, 0.045, 0.045, 0.045, 0.045, 0.04, 0.035, 0.035};
  c.mass = {1.70, 1.38, 1.16, 1.16, 0.93, 0.68, 0.68, 0.50};
  c.home = {0, Deg(15), kPi, Deg(-130), 0, Deg(55), kPi / 2};  // Kinova's "home" position
  return c;
}

// The UR5e from standard DH, T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i):
// joint i turns about z of frame i-1, so joint i+1 sits in link i at
// (a_i, 0, d_i) turned by Rx(alpha_i); joint 1 at the base's origin. Limits
// +-2 pi, the elbow +-pi (its links would meet beyond).
Chain Ur5eChain() {
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Chain c;
  c.frames.push_back({{0, 0, 0}, {1, 0, 0, 0}});
  for (int i = 0; i < 6; ++i) c.frames.push_back({{a[i], 0, d[i]}, QuatRpy(alpha[i], 0, 0)});
  c.limits = {2 * kPi, 2 * kPi, kPi, 2 * kPi, 2 * kPi, 2 * kPi};
  c.radius = {0.07, 0.06, 0.055, 0.045, 0.04, 0.04, 0.035};
  c.mass = {4.0, 3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
  c.home = {0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0};  // elbow up, tool down
  return c;
}

void Put(std::ostringstream& os, const Vec3d& v) { os << v.x << ' ' << v.y << ' ' << v.z; }

// Inertia of a body as a solid cylinder of the link's radius and length
// around its capsule (enough for MuJoCo; the harness never simulates dynamics).
void Inertial(std::ostringstream& os, const Vec3d& to, double radius, double mass) {
  const double len = std::sqrt(to.x * to.x + to.y * to.y + to.z * to.z);
  const double axial = 0.5 * mass * radius * radius;
  const double cross = mass * (3 * radius * radius + len * len) / 12.0;
  const double i = std::max(axial, cross);
  os << "<inertial pos=\"" << to.x / 2 << ' ' << to.y / 2 << ' ' << to.z / 2 << "\" mass=\"" << mass
     << "\" diaginertia=\"" << i << ' ' << i << ' ' << i << "\"/>\n";
}

void Capsule(std::ostringstream& os, int link, const Vec3d& to, double radius) {
  os << "<geom name=\"link_" << link << "\" type=\"capsule\" fromto=\"0 0 0 ";
  Put(os, to);
  os << "\" size=\"" << radius << "\" rgba=\"0.75 0.76 0.78 1\"/>\n";
}

void Shear(std::ostringstream& os, const ShearGeometry& s) {
  os << "<inertial pos=\"0 0 " << s.body_length / 2 << "\" mass=\"1.0\" diaginertia=\"0.004 0.004 0.002\"/>\n"
     << "<site name=\"flange\" pos=\"0 0 0\"/>\n"
     << "<geom name=\"shear_body\" type=\"box\" pos=\"0 0 " << s.body_length / 2 << "\" size=\""
     << s.body_half_x << ' ' << s.body_half_y << ' ' << s.body_length / 2
     << "\" rgba=\"0.85 0.45 0.10 1\"/>\n";
  for (int k = 0; k < 2; ++k) {
    const double y = (k == 0 ? 1 : -1) * (s.opening / 2 + s.jaw_half_y);
    os << "<geom name=\"jaw_" << k << "\" type=\"box\" pos=\"0 " << y << ' ' << s.body_length + s.jaw_length / 2
       << "\" size=\"" << s.jaw_half_x << ' ' << s.jaw_half_y << ' ' << s.jaw_length / 2
       << "\" rgba=\"0.55 0.57 0.60 1\"/>\n";
  }
  os << "<site name=\"tool\" pos=\"0 0 " << s.tool_z() << "\"/>\n";
}

void PutFrame(std::ostringstream& os, const Chain::Frame& f) {
  os << "pos=\"";
  Put(os, f.pos);
  os << "\" quat=\"" << f.quat[0] << ' ' << f.quat[1] << ' ' << f.quat[2] << ' ' << f.quat[3] << '"';
}

std::string ChainMjcf(const std::string& name, const Chain& chain, const ShearGeometry& shear) {
  std::ostringstream os;
  os.precision(17);
  // autolimits: a joint with a range is limited (MuJoCo 2.2.2 needs it or
  // limited="true"); collisions are ours (Bullet), so MuJoCo's are off.
  os << "<mujoco model=\"" << name << "\">\n"
     << "<compiler angle=\"radian\" autolimits=\"true\"/>\n"
     << "<option gravity=\"0 0 -9.81\"/>\n"
     << "<default><geom contype=\"0\" conaffinity=\"0\"/></default>\n"
     << "<worldbody>\n<body name=\"base\">\n";
  // The base's geom reaches up to joint 1, or is a short stub under it.
  const Vec3d stub = chain.frames[0].pos.z > 0 ? chain.frames[0].pos : Vec3d{0, 0, -0.05};
  Inertial(os, stub, chain.radius[0], chain.mass[0]);
  Capsule(os, 0, stub, chain.radius[0]);
  const size_t joints = chain.limits.size();
  for (size_t k = 0; k < joints; ++k) {
    os << "<body name=\"link" << k + 1 << "\" ";
    PutFrame(os, chain.frames[k]);
    os << ">\n<joint name=\"joint_" << k + 1 << "\" type=\"hinge\" axis=\"0 0 1\"";
    if (chain.limits[k] > 0) os << " range=\"" << -chain.limits[k] << ' ' << chain.limits[k] << '"';
    os << "/>\n";
    Inertial(os, chain.frames[k + 1].pos, chain.radius[k + 1], chain.mass[k + 1]);
    Capsule(os, int(k + 1), chain.frames[k + 1].pos, chain.radius[k + 1]);
  }
  os << "<body name=\"shear\" ";
  PutFrame(os, chain.frames.back());
  os << ">\n";
  Shear(os, shear);
  os << "</body>\n";
  for (size_t k = 0; k < joints; ++k) os << "</body>\n";
  os << "</body>\n</worldbody>\n<keyframe><key name=\"home\" qpos=\"";
  for (size_t k = 0; k < chain.home.size(); ++k) os << (k ? " " : "") << chain.home[k];
  os << "\"/></keyframe>\n</mujoco>\n";
  return os.str();
}

}  // namespace

const std::vector<std::string>& ArmModelNames() {
  static const std::vector<std::string> names{"gen3", "ur5e"};
  return names;
}

std::string ArmMjcf(const std::string& model, const ShearGeometry& shear) {
  if (model == "gen3") return ChainMjcf("gen3", Gen3Chain(), shear);
  if (model == "ur5e") return ChainMjcf("ur5e", Ur5eChain(), shear);
  throw InputError("arm model '" + model + "': expected gen3 or ur5e");
}

}  // namespace pb::sim
