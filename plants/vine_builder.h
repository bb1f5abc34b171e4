// Building blocks the grapevine trainings share: a collision index of the
// tubes grown so far (wood, canes, trellis wires) and cane growth with its
// basal buds and count nodes. Internal to plants/.
#pragma once

#include <optional>
#include <vector>

#include "core/geometry.h"
#include "core/polyline.h"
#include "core/rng.h"
#include "plants/grapevine.h"
#include "plants/plant_model.h"

namespace pb::plants::vine {

inline constexpr double kStep = 0.005;            // m between skeleton vertices
inline constexpr double kClearance = 0.002;       // m of air between wood and what grows from or on it
inline constexpr double kWireContact = 0.001;     // m; a cane leaning on a wire stays this clear of it
inline constexpr double kWireClearance = 0.0002;  // m; what the collision test demands of a cane at a wire

// Unit vector with polar angle `lean` from +z and azimuth `azimuth` (from +x).
Vec3 FromAngles(double lean, double azimuth);
// A dense curve resampled at about `step` arc-length spacing, both ends kept.
std::vector<Vec3> Resample(const std::vector<Vec3>& dense, double step = kStep);
std::vector<Eigen::Vector4d> ToSkeleton(const std::vector<Vec3>& p, const std::vector<double>& r);
// Points whose tube (radius r) would cut into `wire` pushed radially out of
// it in the y-z plane, so wood lies on a wire instead of through it.
void WrapAroundWire(std::vector<Vec3>& p, const std::vector<double>& r, const Wire& wire);

enum class TubeKind { kWood, kCane, kWire };

// Tubes already grown, in chunks of segments with bounding boxes, so that a
// candidate is tested only against nearby segments. Required air between
// surfaces: a cane and any other cane, or wood it does not grow from,
// `cane_gap` measured around its buds (radius x `bud_factor`), because the
// pipeline clusters touching canes into one; a tube and a wire
// kWireClearance; wood and the wood it grows from kClearance.
class TubeIndex {
 public:
  TubeIndex(double cane_gap, double bud_factor) : cane_gap_(cane_gap), bud_factor_(bud_factor) {}

  // `exit`: the first segment clear of the parent; the segments before it sit
  // inside the wood the tube grows from, where siblings may merge.
  void Add(TubeKind kind, int organ, int parent, int grandparent, size_t exit, std::vector<Vec3> p,
           std::vector<double> r);

  // The first segment of a candidate that comes too close to an indexed
  // tube, or nullopt when it is clear.
  std::optional<size_t> FirstHit(TubeKind kind, const std::vector<Vec3>& p, const std::vector<double>& r,
                                 int parent, int grandparent, size_t exit) const;

  const std::vector<Vec3>& Points(int organ) const { return Find(organ).p; }
  const std::vector<double>& Radii(int organ) const { return Find(organ).r; }

 private:
  struct Tube {
    TubeKind kind;
    int organ, parent, grandparent;
    size_t exit;
    std::vector<Vec3> p;
    std::vector<double> r;
  };
  struct Chunk {
    size_t tube, begin, end;  // segments [begin, end)
    Vec3 lo, hi;              // box of the chunk's outer surface
  };

  const Tube& Find(int organ) const;
  double Outer(TubeKind kind) const { return kind == TubeKind::kCane ? bud_factor_ : 1.0; }
  std::vector<Chunk> MakeChunks(const Tube& t, size_t index) const;

  double cane_gap_, bud_factor_;
  std::vector<Tube> tubes_;
  std::vector<Chunk> chunks_;
};

// One cane to grow.
struct CaneSpec {
  int parent = -1;
  double attach_s = 0.0;                        // m along the parent
  double azimuth = 0.0;                         // rad from +x: the side the cane leaves toward
  double diameter = 0.008;                      // m, mean over the rules' basal span
  double length = 0.5;                          // m
  int min_nodes = 1;                            // fewer count nodes: no cane
  double exit_min_deg = 40, exit_max_deg = 60;  // angle from vertical it leaves its parent at
  double lean_max_deg = 25;                     // growth direction cone around vertical
  bool dry = false, broken = false;
};

// Grows organs into a PlantModel and keeps them in a TubeIndex.
class VineBuilder {
 public:
  VineBuilder(const GrapevineParams& params, double thickness_span, double bud_vertical_deg,
              PlantModel* plant);

  // The trellis: wires become obstacles, the vine's bay (x0 +- half the vine
  // spacing, minus the posts) bounds its canes.
  void SetTrellis(const Trellis& trellis, double x0);

  int AddWood(SemanticClass cls, int parent, double attach_s, const std::vector<Vec3>& p,
              const std::vector<double>& r, int wood_age, size_t exit = 0);
  // Whether wood from `parent` (clear of it from vertex `exit`) fits.
  bool WoodFits(const std::vector<Vec3>& p, const std::vector<double>& r, int parent, size_t exit) const;
  // First vertex of `p` clear of `parent`'s surface by `margin`, within 5 cm.
  std::optional<size_t> ExitIndex(const std::vector<Vec3>& p, const std::vector<double>& r, int parent,
                                  double margin = kClearance) const;

  // Grows a cane with its nodes; nullopt when there is no room for it.
  std::optional<int> AddCane(const CaneSpec& spec, Rng& rng);

  Polyline Axis(int organ) const { return Polyline(index_.Points(organ)); }
  const std::vector<double>& Radii(int organ) const { return index_.Radii(organ); }
  // Largest base radius a cane of the range can have (its taper scaled to
  // the thickest mean diameter).
  double CaneBaseRadiusBound() const;
  // Base radius of the cane `spec` will grow (at most: growing it longer
  // only thins its base).
  double CaneBaseRadius(const CaneSpec& spec) const;

 private:
  struct Grown {
    std::vector<Vec3> p;
    std::vector<double> r;
    size_t exit = 0;
    std::vector<double> nodes;
  };
  std::vector<Vec3> CaneAxis(const Vec3& base, double length, const CaneSpec& spec, double clear, int attempt,
                             Rng& rng) const;
  void ApplyCatchWires(std::vector<Vec3>& p, const std::vector<double>& r, Rng& rng) const;
  std::optional<Grown> Place(const CaneSpec& spec, double length, const std::vector<double>& internodes,
                             Rng& rng) const;
  void AddNodes(int cane, const Grown& g, const CaneSpec& spec, Rng& rng);
  int Grandparent(int parent) const;

  const GrapevineParams& gp_;
  double thickness_span_, bud_vertical_deg_;
  PlantModel* plant_;
  TubeIndex index_;
  std::vector<Wire> catch_wires_;  // sorted by height
  double bay_lo_ = -1e9, bay_hi_ = 1e9;
  double droop_z_ = 1e9;  // canes above this arch over
};

}  // namespace pb::plants::vine
