#include "plants/plant_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.h"
#include "plants/agronomy/spur_pruning.h"

namespace pb::plants {
namespace {

constexpr const char* kSchema = "prunebench.plant/1";

bool IsTubular(const Organ& o) { return !o.skeleton.empty(); }

Json OrganToJson(const Organ& o) {
  Json j = Json::object();
  j["id"] = o.id;
  j["class"] = std::string(ClassName(o.cls));
  j["parent"] = o.parent;
  j["attach_s"] = o.attach_s;
  // Attributes appear only when set, so documents without them round-trip.
  if (o.wood_age != 0) j["wood_age"] = o.wood_age;
  if (o.dry) j["dry"] = true;
  if (o.broken) j["broken"] = true;
  if (o.wound) j["wound"] = true;
  if (IsTubular(o)) {
    Json sk = Json::array();
    for (const auto& p : o.skeleton) sk.push_back(Json::array({p[0], p[1], p[2], p[3]}));
    j["skeleton"] = std::move(sk);
    return j;
  }
  j["position"] = Vec3ToJson(o.position);
  j["radius"] = o.radius;
  if (!o.mesh.empty()) {
    Json v = Json::array(), t = Json::array();
    for (const Vec3& p : o.mesh.vertices) v.push_back(Json::array({p.x(), p.y(), p.z()}));
    for (const auto& f : o.mesh.triangles) t.push_back(Json::array({f[0], f[1], f[2]}));
    j["mesh"] = Json{{"vertices", std::move(v)}, {"triangles", std::move(t)}};
  }
  // Nodes always carry bud and rank; other point organs only when set.
  if (o.cls == SemanticClass::kNode || !o.bud_direction.isZero(0.0))
    j["bud_direction"] = Vec3ToJson(o.bud_direction);
  if (!o.bud.empty()) j["bud"] = o.bud;
  if (o.cls == SemanticClass::kNode || o.rank != 0) j["rank"] = o.rank;
  if (o.basal) j["basal"] = true;
  return j;
}

SurfaceMesh MeshFromJson(const Json& j, const std::string& where) {
  SurfaceMesh m;
  const Json& v = JsonField(j, "vertices", where);
  const Json& t = JsonField(j, "triangles", where);
  if (!v.is_array() || !t.is_array() || t.empty())
    throw InputError(where + ": 'vertices' and 'triangles' must be non-empty arrays");
  for (size_t i = 0; i < v.size(); ++i) {
    bool ok = v[i].is_array() && v[i].size() == 3;
    for (size_t k = 0; ok && k < 3; ++k) ok = v[i][k].is_number() && std::isfinite(v[i][k].get<double>());
    if (!ok) throw InputError(where + ": vertex " + std::to_string(i) + " must be [x, y, z], got " + v[i].dump());
    m.vertices.emplace_back(v[i][0].get<double>(), v[i][1].get<double>(), v[i][2].get<double>());
  }
  for (size_t i = 0; i < t.size(); ++i) {
    bool ok = t[i].is_array() && t[i].size() == 3;
    for (size_t k = 0; ok && k < 3; ++k)
      ok = t[i][k].is_number_integer() && t[i][k].get<int64_t>() >= 0 && t[i][k].get<int64_t>() < int64_t(v.size());
    if (!ok)
      throw InputError(where + ": triangle " + std::to_string(i) + " must be 3 vertex indices below " +
                       std::to_string(v.size()) + ", got " + t[i].dump());
    m.triangles.emplace_back(t[i][0].get<int>(), t[i][1].get<int>(), t[i][2].get<int>());
  }
  return m;
}

Json PotToJson(const Pot& p) {
  return Json{{"base", Vec3ToJson(p.base)}, {"top_diameter", p.top_diameter},
              {"bottom_diameter", p.bottom_diameter}, {"height", p.height},
              {"soil_depth", p.soil_depth}, {"wall", p.wall}};
}

Pot PotFromJson(const Json& j, const std::string& where) {
  Pot p;
  p.base = JsonVec3(j, "base", where);
  auto positive = [&](const char* key) {
    const double v = JsonNumber(j, key, where);
    if (!(v > 0)) throw InputError(where + ": field '" + key + "' must be positive");
    return v;
  };
  p.top_diameter = positive("top_diameter");
  p.bottom_diameter = positive("bottom_diameter");
  p.height = positive("height");
  p.wall = positive("wall");
  p.soil_depth = JsonNumber(j, "soil_depth", where);
  if (p.soil_depth < 0 || p.soil_depth >= p.height)
    throw InputError(where + ": field 'soil_depth' must be in [0, height)");
  return p;
}

bool OptionalBool(const Json& j, const char* key, const std::string& where) {
  return j.contains(key) && JsonBool(j, key, where);
}

Organ OrganFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected an organ object");
  Organ o;
  o.id = int(JsonInt(j, "id", where));
  const std::string cls = JsonString(j, "class", where);
  const auto parsed = ClassFromName(cls);
  if (!parsed || !IsPlantClass(*parsed))
    throw InputError(where + ": field 'class' = '" + cls + "': not a plant organ class");
  o.cls = *parsed;
  o.parent = int(JsonInt(j, "parent", where));
  o.attach_s = JsonNumber(j, "attach_s", where);
  if (j.contains("wood_age")) {
    o.wood_age = int(JsonInt(j, "wood_age", where));
    if (o.wood_age < 0) throw InputError(where + ": field 'wood_age' must not be negative");
  }
  o.dry = OptionalBool(j, "dry", where);
  o.broken = OptionalBool(j, "broken", where);
  o.wound = OptionalBool(j, "wound", where);
  if (j.contains("skeleton")) {
    const Json& sk = j["skeleton"];
    if (!sk.is_array() || sk.size() < 2)
      throw InputError(where + ": field 'skeleton' must be a list of at least 2 [x, y, z, r] points");
    for (size_t i = 0; i < sk.size(); ++i) {
      const Json& p = sk[i];
      bool ok = p.is_array() && p.size() == 4;
      for (size_t k = 0; ok && k < 4; ++k) ok = p[k].is_number() && std::isfinite(p[k].get<double>());
      if (!ok || p[3].get<double>() < 0)
        throw InputError(where + ": field 'skeleton' point " + std::to_string(i) +
                         " must be [x, y, z, r] with r >= 0, got " + p.dump());
      o.skeleton.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>(), p[3].get<double>());
    }
    return o;
  }
  o.position = JsonVec3(j, "position", where);
  o.radius = JsonNumber(j, "radius", where);
  if (o.radius < 0) throw InputError(where + ": field 'radius' must not be negative");
  if (o.cls == SemanticClass::kNode || j.contains("bud_direction"))
    o.bud_direction = JsonVec3(j, "bud_direction", where);
  if (j.contains("bud")) {
    o.bud = JsonString(j, "bud", where);
    if (o.bud != "up" && o.bud != "down" && o.bud != "side" && o.bud != "flower")
      throw InputError(where + ": field 'bud' = '" + o.bud + "': expected up, down, side or flower");
  }
  if (j.contains("mesh")) o.mesh = MeshFromJson(j["mesh"], where + ": field 'mesh'");
  if (o.cls == SemanticClass::kNode || j.contains("rank")) o.rank = int(JsonInt(j, "rank", where));
  o.basal = OptionalBool(j, "basal", where);
  return o;
}

Json TrellisToJson(const Trellis& t) {
  Json wires = Json::array();
  for (const Wire& w : t.wires)
    wires.push_back(Json{{"name", w.name}, {"y", w.y}, {"z", w.z}, {"diameter", w.diameter}});
  return Json{{"vine_spacing", t.vine_spacing}, {"row_spacing", t.row_spacing},
              {"post_diameter", t.post_diameter}, {"post_height", t.post_height},
              {"vines_per_post", t.vines_per_post}, {"pot_diameter", t.pot_diameter},
              {"pot_height", t.pot_height}, {"wires", std::move(wires)}};
}

Trellis TrellisFromJson(const Json& j, const std::string& where) {
  Trellis t;
  auto non_negative = [&](const char* key) {
    const double v = JsonNumber(j, key, where);
    if (v < 0) throw InputError(where + ": field '" + key + "' must not be negative");
    return v;
  };
  t.vine_spacing = non_negative("vine_spacing");
  t.row_spacing = non_negative("row_spacing");
  t.post_diameter = non_negative("post_diameter");
  t.post_height = non_negative("post_height");
  t.pot_diameter = non_negative("pot_diameter");
  t.pot_height = non_negative("pot_height");
  t.vines_per_post = int(JsonInt(j, "vines_per_post", where));
  if (t.vines_per_post < 1) throw InputError(where + ": field 'vines_per_post' must be at least 1");
  const Json& wires = JsonField(j, "wires", where);
  if (!wires.is_array()) throw InputError(where + ": field 'wires' must be an array");
  for (size_t i = 0; i < wires.size(); ++i) {
    const std::string at = where + " wire " + std::to_string(i);
    Wire w;
    w.name = JsonString(wires[i], "name", at);
    w.y = JsonNumber(wires[i], "y", at);
    w.z = JsonNumber(wires[i], "z", at);
    w.diameter = JsonNumber(wires[i], "diameter", at);
    if (!(w.diameter > 0)) throw InputError(at + ": field 'diameter' must be positive");
    t.wires.push_back(std::move(w));
  }
  return t;
}

// --- surface sampling shared by the PLY and OBJ writers ---------------------

// An orthonormal frame (u, v) perpendicular to the skeleton at each vertex,
// parallel-transported so rings do not twist along a bending organ.
struct Frame {
  Vec3 t, u, v;
};

std::vector<Frame> SkeletonFrames(const std::vector<Eigen::Vector4d>& sk) {
  std::vector<Frame> frames(sk.size());
  for (size_t i = 0; i < sk.size(); ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, sk.size() - 1);
    Vec3 t = sk[b].head<3>() - sk[a].head<3>();
    t = t.norm() > 1e-12 ? Vec3(t.normalized()) : (i > 0 ? frames[i - 1].t : Vec3::UnitZ());
    Vec3 u = i == 0 ? AnyPerpendicular(t) : Vec3(frames[i - 1].u - frames[i - 1].u.dot(t) * t);
    if (u.norm() < 1e-9) u = AnyPerpendicular(t);
    u.normalize();
    frames[i] = {t, u, t.cross(u)};
  }
  return frames;
}

std::string Fmt(const char* format, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a, b, c);
  return buf;
}

constexpr double kPlySpacing = 0.003;          // m between surface samples (a preview, not a scan)
constexpr int kObjRing = 8;                    // vertices per skeleton ring
constexpr int kObjStacks = 6, kObjSlices = 8;  // node spheres

}  // namespace

agronomy::PlantGraph ToPlantGraph(const PlantModel& plant, double thickness_span) {
  agronomy::PlantGraph graph;
  graph.organs.reserve(plant.organs.size());
  for (size_t i = 0; i < plant.organs.size(); ++i) {
    const Organ& o = plant.organs[i];
    PB_CHECK(o.id == int(i), "organ ids must equal their index");
    agronomy::GraphOrgan g;
    g.id = o.id;
    g.cls = o.cls;
    g.parent = o.parent;
    g.attach_s = o.attach_s;
    if (IsTubular(o)) {
      std::vector<Vec3> pts;
      pts.reserve(o.skeleton.size());
      for (const auto& p : o.skeleton) {
        pts.push_back(p.head<3>());
        g.radius.push_back(p[3]);
      }
      g.axis = Polyline(std::move(pts));
      g.position = g.axis.points().front();
      // Every tubular organ gets the rules' thickness definition; the rules
      // only read it on canes.
      g.diameter = agronomy::MeanBasalDiameter(g, thickness_span);
    } else {
      g.position = o.position;
      g.diameter = 2.0 * o.radius;
    }
    g.wood_age = o.wood_age;
    g.dry = o.dry;
    g.broken = o.broken;
    g.basal = o.basal;
    g.bud_direction = o.bud_direction;
    graph.organs.push_back(std::move(g));
  }
  graph.regions = plant.regions;
  graph.LinkChildren();
  return graph;
}

Json PlantToJson(const PlantModel& plant) {
  Json j = Json::object();
  j["schema"] = kSchema;
  j["species"] = plant.species;
  j["seed"] = plant.seed;
  j["params"] = plant.params;
  Json organs = Json::array();
  for (const auto& o : plant.organs) organs.push_back(OrganToJson(o));
  j["organs"] = std::move(organs);
  Json regions = Json::array();
  for (const auto& r : plant.regions) {
    Json ids = Json::array({r.base_organ});
    for (int c : r.canes) ids.push_back(c);
    regions.push_back(Json{{"id", r.id}, {"organs", std::move(ids)}, {"anchor", Vec3ToJson(r.anchor)}});
  }
  j["pruning_regions"] = std::move(regions);
  j["cuts"] = agronomy::CutsToJson(plant.cuts);
  if (plant.trellis) j["trellis"] = TrellisToJson(*plant.trellis);
  if (plant.pot) j["pot"] = PotToJson(*plant.pot);
  return j;
}

PlantModel PlantFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected a plant.json object");
  const std::string schema = JsonString(j, "schema", where);
  if (schema != kSchema)
    throw InputError(where + ": field 'schema' = '" + schema + "': expected '" + kSchema + "'");
  PlantModel plant;
  plant.species = JsonString(j, "species", where);
  const Json& seed = JsonField(j, "seed", where);
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<int64_t>() >= 0))
    throw InputError(where + ": field 'seed' must be a non-negative integer, got " + seed.dump());
  plant.seed = seed.get<uint64_t>();
  plant.params = JsonField(j, "params", where);
  if (!plant.params.is_object()) throw InputError(where + ": field 'params' must be an object");

  const Json& organs = JsonField(j, "organs", where);
  if (!organs.is_array()) throw InputError(where + ": field 'organs' must be an array");
  for (size_t i = 0; i < organs.size(); ++i) {
    const std::string at = where + ": organ " + std::to_string(i);
    Organ o = OrganFromJson(organs[i], at);
    if (o.id != int(i))
      throw InputError(at + ": field 'id' = " + std::to_string(o.id) + ": expected " + std::to_string(i) +
                       " (organs are listed by id)");
    plant.organs.push_back(std::move(o));
  }
  const int n = int(plant.organs.size());
  auto organ_ref = [&](int id, const std::string& at, const char* field, bool allow_none) {
    if ((allow_none && id == -1) || (id >= 0 && id < n)) return;
    throw InputError(at + ": field '" + field + "' = " + std::to_string(id) + ": no such organ (" +
                     std::to_string(n) + " organs)");
  };
  for (const auto& o : plant.organs)
    organ_ref(o.parent, where + ": organ " + std::to_string(o.id), "parent", true);

  const Json& regions = JsonField(j, "pruning_regions", where);
  if (!regions.is_array()) throw InputError(where + ": field 'pruning_regions' must be an array");
  for (size_t i = 0; i < regions.size(); ++i) {
    const std::string at = where + ": pruning region " + std::to_string(i);
    agronomy::GraphRegion r;
    r.id = int(JsonInt(regions[i], "id", at));
    const Json& ids = JsonField(regions[i], "organs", at);
    if (!ids.is_array() || ids.empty())
      throw InputError(at + ": field 'organs' must list the base organ then the canes");
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!ids[k].is_number_integer())
        throw InputError(at + ": field 'organs' must hold organ ids, got " + ids[k].dump());
      const int id = ids[k].get<int>();
      organ_ref(id, at, "organs", k == 0);
      if (k == 0) {
        r.base_organ = id;
      } else {
        r.canes.push_back(id);
      }
    }
    r.anchor = JsonVec3(regions[i], "anchor", at);
    plant.regions.push_back(std::move(r));
  }

  plant.cuts = agronomy::CutsFromJson(JsonField(j, "cuts", where), where);
  for (const auto& c : plant.cuts)
    organ_ref(c.organ, where + ": cut " + std::to_string(c.id), "organ", false);
  if (j.contains("trellis")) plant.trellis = TrellisFromJson(j["trellis"], where + ": trellis");
  if (j.contains("pot")) plant.pot = PotFromJson(j["pot"], where + ": pot");
  return plant;
}

std::vector<double> PostPositions(const Trellis& trellis, double x_lo, double x_hi) {
  std::vector<double> xs;
  const double period = trellis.vine_spacing * trellis.vines_per_post;
  if (!(period > 0) || !(x_hi >= x_lo)) return xs;
  const double first = 0.5 * trellis.vine_spacing;
  for (double k = std::ceil((x_lo - first) / period); first + k * period <= x_hi; k += 1)
    xs.push_back(first + k * period);
  return xs;
}

PlantModel Translated(const PlantModel& plant, const Vec3& offset) {
  PlantModel out = plant;
  for (Organ& o : out.organs) {
    for (auto& q : o.skeleton) q.head<3>() += offset;
    if (o.skeleton.empty()) o.position += offset;
    for (Vec3& v : o.mesh.vertices) v += offset;
  }
  for (auto& r : out.regions) r.anchor += offset;
  for (auto& c : out.cuts) c.position += offset;
  if (out.trellis)
    for (Wire& w : out.trellis->wires) {
      w.y += offset.y();
      w.z += offset.z();
    }
  if (out.pot) out.pot->base += offset;
  return out;
}

PlantModel ReadPlantJson(const std::filesystem::path& path) {
  return PlantFromJson(ReadJsonFile(path), path.string());
}

void WritePlantPly(const std::filesystem::path& path, const PlantModel& plant) {
  // Samples every kPlySpacing along and around each tube, and a Fibonacci
  // lattice on each node sphere: deterministic, no random jitter.
  std::string body;
  size_t count = 0;
  auto emit = [&](const Vec3& p, const Vec3& n, const Organ& o) {
    const auto c = ClassColor(o.cls);
    char line[192];
    // Positions to 10 um, normals to 1e-3.
    const int len =
        std::snprintf(line, sizeof(line), "%.5f %.5f %.5f %.3f %.3f %.3f %d %d %d %d %d\n", p.x(), p.y(),
                      p.z(), n.x(), n.y(), n.z(), c[0], c[1], c[2], int(ToId(o.cls)), o.id);
    body.append(line, size_t(len));
    ++count;
  };
  for (const auto& o : plant.organs) {
    if (IsTubular(o)) {
      const auto frames = SkeletonFrames(o.skeleton);
      for (size_t i = 0; i + 1 < o.skeleton.size(); ++i) {
        const Vec3 a = o.skeleton[i].head<3>(), b = o.skeleton[i + 1].head<3>();
        const int steps = std::max(1, int(std::ceil((b - a).norm() / kPlySpacing)));
        for (int k = 0; k < steps; ++k) {
          const double t = double(k) / steps;
          const Vec3 c = a + t * (b - a);
          const double r = (1 - t) * o.skeleton[i][3] + t * o.skeleton[i + 1][3];
          const Vec3 u = ((1 - t) * frames[i].u + t * frames[i + 1].u).normalized();
          const Vec3 v = ((1 - t) * frames[i].v + t * frames[i + 1].v).normalized();
          const int around = std::max(6, int(std::ceil(2 * std::numbers::pi * r / kPlySpacing)));
          for (int m = 0; m < around; ++m) {
            const double phi = 2 * std::numbers::pi * (m + 0.5 * (k % 2)) / around;
            const Vec3 n = std::cos(phi) * u + std::sin(phi) * v;
            emit(c + r * n, n, o);
          }
        }
      }
    } else if (!o.mesh.empty()) {
      // A barycentric grid on each triangle, about kPlySpacing apart.
      for (const auto& tri : o.mesh.triangles) {
        const Vec3 &a = o.mesh.vertices[size_t(tri[0])], &b = o.mesh.vertices[size_t(tri[1])],
                   &c = o.mesh.vertices[size_t(tri[2])];
        const Vec3 n = (b - a).cross(c - a);
        if (n.norm() < 1e-15) continue;
        const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int steps = std::max(1, int(std::ceil(edge / kPlySpacing)));
        for (int i = 0; i < steps; ++i)
          for (int k = 0; i + k < steps; ++k) {
            const double u = (i + 1.0 / 3) / steps, v = (k + 1.0 / 3) / steps;
            emit(a + u * (b - a) + v * (c - a), n.normalized(), o);
          }
      }
    } else if (o.radius > 0) {
      const double area = 4 * std::numbers::pi * o.radius * o.radius;
      const int pts = std::max(12, int(std::ceil(area / (kPlySpacing * kPlySpacing))));
      const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
      for (int k = 0; k < pts; ++k) {
        const double z = 1.0 - 2.0 * (k + 0.5) / pts;
        const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
        const Vec3 n(rr * std::cos(golden * k), rr * std::sin(golden * k), z);
        emit(o.position + o.radius * n, n, o);
      }
    }
  }
  std::string header = "ply\nformat ascii 1.0\ncomment prunebench plant " + plant.species + " seed " +
                       std::to_string(plant.seed) + "\nelement vertex " + std::to_string(count) +
                       "\nproperty float x\nproperty float y\nproperty float z\n"
                       "property float nx\nproperty float ny\nproperty float nz\n"
                       "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                       "property uchar class\nproperty int organ\nend_header\n";
  WriteFileAtomic(path, header + body);
}

void WritePlantObj(const std::filesystem::path& path, const PlantModel& plant) {
  std::string out = "# prunebench plant " + plant.species + " seed " + std::to_string(plant.seed) + "\n";
  size_t next_vertex = 1;  // OBJ indices are 1-based and global
  auto vertex = [&](const Vec3& p) {
    out += Fmt("v %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
    return next_vertex++;
  };
  auto face = [&](size_t a, size_t b, size_t c) {
    out += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
  };
  for (const auto& o : plant.organs) {
    if (!IsTubular(o) && o.radius <= 0 && o.mesh.empty()) continue;
    out += "g organ_" + std::to_string(o.id) + "_" + std::string(ClassName(o.cls)) + "\n";
    if (!o.mesh.empty()) {
      const size_t first = next_vertex;
      for (const Vec3& v : o.mesh.vertices) vertex(v);
      for (const auto& t : o.mesh.triangles) face(first + size_t(t[0]), first + size_t(t[1]), first + size_t(t[2]));
    } else if (IsTubular(o)) {
      // Rings of kObjRing vertices, quads split into triangles, capped ends.
      const auto frames = SkeletonFrames(o.skeleton);
      const size_t first = next_vertex;
      for (size_t i = 0; i < o.skeleton.size(); ++i)
        for (int m = 0; m < kObjRing; ++m) {
          const double phi = 2 * std::numbers::pi * m / kObjRing;
          vertex(o.skeleton[i].head<3>() +
                 o.skeleton[i][3] * (std::cos(phi) * frames[i].u + std::sin(phi) * frames[i].v));
        }
      auto ring = [&](size_t i, int m) { return first + i * kObjRing + size_t(m % kObjRing); };
      for (size_t i = 0; i + 1 < o.skeleton.size(); ++i)
        for (int m = 0; m < kObjRing; ++m) {
          face(ring(i, m), ring(i, m + 1), ring(i + 1, m + 1));
          face(ring(i, m), ring(i + 1, m + 1), ring(i + 1, m));
        }
      const size_t base = vertex(o.skeleton.front().head<3>());
      const size_t tip = vertex(o.skeleton.back().head<3>());
      const size_t last = o.skeleton.size() - 1;
      for (int m = 0; m < kObjRing; ++m) {
        face(base, ring(0, m + 1), ring(0, m));
        face(tip, ring(last, m), ring(last, m + 1));
      }
    } else {
      // UV sphere: two poles and (kObjStacks - 1) rings of kObjSlices.
      const size_t south = vertex(o.position - o.radius * Vec3::UnitZ());
      for (int st = 1; st < kObjStacks; ++st) {
        const double theta = std::numbers::pi * st / kObjStacks - std::numbers::pi / 2;
        for (int sl = 0; sl < kObjSlices; ++sl) {
          const double phi = 2 * std::numbers::pi * sl / kObjSlices;
          vertex(o.position + o.radius * Vec3(std::cos(theta) * std::cos(phi),
                                              std::cos(theta) * std::sin(phi), std::sin(theta)));
        }
      }
      const size_t north = vertex(o.position + o.radius * Vec3::UnitZ());
      auto at = [&](int st, int sl) {
        return south + 1 + size_t(st - 1) * kObjSlices + size_t(sl % kObjSlices);
      };
      for (int sl = 0; sl < kObjSlices; ++sl) {
        face(south, at(1, sl + 1), at(1, sl));
        face(north, at(kObjStacks - 1, sl), at(kObjStacks - 1, sl + 1));
        for (int st = 1; st + 1 < kObjStacks; ++st) {
          face(at(st, sl), at(st, sl + 1), at(st + 1, sl + 1));
          face(at(st, sl), at(st + 1, sl + 1), at(st + 1, sl));
        }
      }
    }
  }
  WriteFileAtomic(path, out);
}

}  // namespace pb::plants
