// The procedural face's topology and neutral: a latitude/longitude head grid with three rectangular
// holes, each filled by a tube of rings (the lips rolling into a closed mouth cavity; the eyelids on
// spheres around the eyeballs), and two eyeball spheres.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "oris/importer/rig/procedural_face_layout.h"

namespace oris::importer::procedural {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double deg(double d) { return d * kPi / 180.0; }

// Head grid resolution: columns around (denser at the front), rows from the bottom pole to the top one.
constexpr int kColumns = 72;
constexpr int kRows = 84;
constexpr double kFrontDensity = 0.45;  // column spacing at the front is (1 - this) times the mean
// Eyeballs: latitude rows from the front pole, longitude columns.
constexpr int kEyeballRows = 12;
constexpr int kEyeballColumns = 24;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// A compact smooth bump: (1 - r^2)^3 for r < 1, else 0.
double bump(double r2) { return r2 >= 1.0 ? 0.0 : (1.0 - r2) * (1.0 - r2) * (1.0 - r2); }
double bump2(double dx, double rx, double dy, double ry) { return bump((dx / rx) * (dx / rx) + (dy / ry) * (dy / ry)); }

// Relief of the front of the face along +Z, cm: nose, brow, cheekbones, muzzle, chin, eye sockets.
double face_relief(const FaceDimensions& d, double x, double y) {
  double z = 0.0;
  // Nose: a ridge from the nasion (y = 2.2) growing to the tip (y = -2.6), then the columella.
  const double tip_y = -2.6, nasion_y = 2.2;
  double height;
  if (y > nasion_y) {
    height = 0.35 * std::pow(std::max(0.0, 1.0 - (y - nasion_y) * (y - nasion_y) / 1.0), 2);
  } else if (y > tip_y) {
    const double t = (nasion_y - y) / (nasion_y - tip_y);
    height = 0.35 + 1.35 * std::pow(t, 1.8);
  } else {
    height = 1.7 * std::pow(std::max(0.0, 1.0 - (y - tip_y) * (y - tip_y) / 1.1), 2);
  }
  const double width = 1.1 + 0.8 * smoothstep(nasion_y, tip_y, y);
  const double r = std::min(1.0, std::abs(x) / width);
  z += height * std::pow(1.0 - r, 4) * (4.0 * r + 1.0);  // a rounded ridge (Wendland's C2 profile)
  // Nostril wings.
  z += 0.65 * (bump2(x - 1.0, 0.75, y + 2.9, 0.6) + bump2(x + 1.0, 0.75, y + 2.9, 0.6));
  // Brow ridge, cheekbones, the muzzle around the mouth, the chin.
  z += 0.45 * bump2(x, 5.5, y - 3.4, 1.3);
  z += 0.5 * (bump2(x - 3.8, 2.2, y + 0.8, 1.8) + bump2(x + 3.8, 2.2, y + 0.8, 1.8));
  z += 0.9 * bump2(x, 3.6, y - d.mouth_y - 0.2, 2.8);
  z += 0.7 * bump2(x, 2.2, y + 9.6, 1.6);
  // Eye sockets.
  z -= 0.45 * (bump2(x - d.eye_x, 3.0, y - d.eye_y, 2.6) + bump2(x + d.eye_x, 3.0, y - d.eye_y, 2.6));
  return z;
}

// How much of the relief applies at ellipsoid depth z: all of it on the front, none on the back.
double relief_weight(double ellipsoid_z) { return smoothstep(1.5, 5.5, ellipsoid_z); }

// The lip profile, one row per mouth ring from the vermilion border inward: the corner's half width,
// the middle's height above (upper lip) or below (lower lip) the mouth line, and the depth offsets from
// the head surface at the middle and at the corner. cm.
struct LipRing {
  double half_width, dy_upper, dy_lower, off_upper, off_lower, off_corner;
};
constexpr LipRing kLipRings[] = {
    {2.85, 1.00, -1.05, 0.05, 0.02, 0.00},    // vermilion border
    {2.75, 0.78, -0.85, 0.28, 0.30, -0.02},
    {2.65, 0.52, -0.58, 0.40, 0.45, -0.05},   // the front of the lips
    {2.58, 0.28, -0.32, 0.36, 0.40, -0.08},
    {2.53, 0.10, -0.12, 0.20, 0.22, -0.10},
    {2.50, 0.02, -0.02, -0.02, -0.02, -0.13},  // lip edge: the lips meet
    {2.47, 0.06, -0.06, -0.25, -0.25, -0.30},
    {2.44, 0.18, -0.18, -0.45, -0.45, -0.50},
    {2.42, 0.40, -0.42, -0.62, -0.62, -0.70},
    {2.40, 0.70, -0.72, -0.75, -0.75, -0.85},
    // the cavity: offsets from the surface at the mouth's middle
    {2.50, 1.00, -1.00, -1.10, -1.10, -1.20},
    {2.70, 1.40, -1.40, -1.80, -1.80, -1.80},
    {2.70, 1.50, -1.50, -2.70, -2.70, -2.60},
    {2.30, 1.20, -1.20, -3.50, -3.50, -3.40},
    {1.40, 0.60, -0.60, -4.00, -4.00, -3.95},
};
static_assert(std::size(kLipRings) == kMouthRingCount - kMouthVermilion0);
constexpr double kCavityCapOffset = -4.2;

// The lid rings: the lateral and the medial canthus' azimuth around the eyeball center, the middle's
// elevation above (upper) and below (lower) the eye center, and the distance to the eyeball center
// beyond the eyeball's radius. Degrees, cm.
struct LidRing {
  double lateral_deg, medial_deg, upper_deg, lower_deg, gap;
};
constexpr LidRing kLidRings[] = {
    {73.0, 58.0, 50.0, 44.0, 0.12},
    {69.0, 55.0, 40.0, 33.0, 0.12},
    {66.0, 52.0, 32.0, 24.0, 0.12},
    {63.0, 50.0, 25.0, 17.0, 0.11},   // the lid margin
    {62.0, 49.0, 23.5, 15.5, 0.07},   // the eye opening's border
};
static_assert(std::size(kLidRings) == kEyeRingCount - kEyeLid0);


struct Builder {
  FaceLayout& f;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> tris;

  int add_vertex(const Eigen::Vector3d& p, const VertexInfo& vi) {
    points.push_back(p);
    f.info.push_back(vi);
    return static_cast<int>(points.size()) - 1;
  }
  void add_triangle(int a, int b, int c) { tris.emplace_back(a, b, c); }
  // (a, b, c, d) counter-clockwise seen from outside.
  void add_quad(int a, int b, int c, int d) {
    add_triangle(a, b, c);
    add_triangle(a, c, d);
  }
  // Quads between two rings of the same size (ring `outer` is nearer the hole's border).
  void join_rings(const std::vector<int>& outer, const std::vector<int>& inner) {
    const size_t n = outer.size();
    for (size_t m = 0; m < n; ++m) {
      const size_t m1 = (m + 1) % n;
      add_quad(outer[m], inner[m], inner[m1], outer[m1]);
    }
  }
};

// Slot m of a ring of size n: where it lies along its half and which half.
void slot_position(int m, int n, double& s, bool& upper) {
  const int half = n / 2;
  upper = m <= half;
  s = upper ? static_cast<double>(m) / half : static_cast<double>(n - m) / half;
}

// The border of the grid hole [c0, c1] x [r0, r1] in slot order: from the middle of the -X side up,
// along the top toward +X, down the +X side, back along the bottom, up the -X side.
std::vector<int> hole_border(const FaceLayout& f, int c0, int c1, int r0, int r1) {
  const int rm = (r0 + r1) / 2;
  auto at = [&](int c, int r) { return f.grid_vertex[static_cast<size_t>(r * f.columns + c)]; };
  std::vector<int> ring;
  for (int r = rm; r < r1; ++r) ring.push_back(at(c0, r));
  for (int c = c0; c < c1; ++c) ring.push_back(at(c, r1));
  for (int r = r1; r > r0; --r) ring.push_back(at(c1, r));
  for (int c = c1; c > c0; --c) ring.push_back(at(c, r0));
  for (int r = r0; r < rm; ++r) ring.push_back(at(c0, r));
  return ring;
}

// The grid column whose x, at latitude `row_angle`, is nearest `x`.
int nearest_column(const FaceLayout& f, double row_angle, double x) {
  int best = 0;
  double best_d = 1e30;
  for (int c = 0; c < f.columns; ++c) {
    const double u = f.column_angle[static_cast<size_t>(c)];
    if (std::abs(u) > kPi / 2) continue;
    const double d = std::abs(f.dims.head_radius_x * std::cos(row_angle) * std::sin(u) - x);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}
int nearest_row(const FaceLayout& f, double y) {
  int best = 0;
  double best_d = 1e30;
  for (int r = 0; r < f.rows; ++r) {
    const double d = std::abs(f.dims.head_center_y + f.dims.head_radius_y * std::sin(f.row_angle[static_cast<size_t>(r)]) - y);
    if (d < best_d) best_d = d, best = r;
  }
  return best;
}

struct Hole {
  int c0, c1, r0, r1;
  bool contains_quad(int c, int r) const { return c >= c0 && c < c1 && r >= r0 && r < r1; }
  bool contains_vertex(int c, int r) const { return c > c0 && c < c1 && r > r0 && r < r1; }
};

}  // namespace

std::vector<int> RingSet::upper_chain(int ring) const {
  const auto& r = rings[static_cast<size_t>(ring)];
  return std::vector<int>(r.begin(), r.begin() + ring_size / 2 + 1);
}
std::vector<int> RingSet::lower_chain(int ring) const {
  const auto& r = rings[static_cast<size_t>(ring)];
  std::vector<int> chain{r[0]};
  for (int m = ring_size - 1; m >= ring_size / 2; --m) chain.push_back(r[static_cast<size_t>(m)]);
  return chain;
}

double FaceLayout::head_z(double x, double y) const {
  const double ex = x / dims.head_radius_x, ey = (y - dims.head_center_y) / dims.head_radius_y;
  const double ez = dims.head_radius_z * std::sqrt(std::max(0.0, 1.0 - ex * ex - ey * ey));
  return ez + relief_weight(ez) * face_relief(dims, x, y);
}

namespace {

// The grid's longitudes (denser on the face) and latitudes.
void grid_angles(FaceLayout& f) {
  f.columns = kColumns;
  f.rows = kRows;
  for (int c = 0; c < kColumns; ++c) {
    const double t = 2.0 * c / kColumns - 1.0;
    f.column_angle.push_back(kPi * (t - kFrontDensity / kPi * std::sin(kPi * t)));
  }
  // Longitude 0 (the face's middle) is column kColumns / 2; column 0 is the back (-pi).
  for (int r = 0; r < kRows; ++r) f.row_angle.push_back(-kPi / 2 + kPi * (r + 1) / (kRows + 1));
}

// The holes: the mouth (centered on column kColumns / 2) and the eyes (mirror images), in that order:
// mouth, right eye, left eye.
std::array<Hole, 3> face_holes(const FaceLayout& f) {
  const FaceDimensions& d = f.dims;
  const double mouth_lat = std::asin((d.mouth_y - d.head_center_y) / d.head_radius_y);
  const int mouth_half_columns = nearest_column(f, mouth_lat, 4.1) - kColumns / 2;
  Hole mouth{kColumns / 2 - mouth_half_columns, kColumns / 2 + mouth_half_columns, nearest_row(f, d.mouth_y - 2.4),
             nearest_row(f, d.mouth_y + 1.9)};
  if ((mouth.r1 - mouth.r0) % 2) --mouth.r0;
  const double eye_lat = std::asin((d.eye_y - d.head_center_y) / d.head_radius_y);
  Hole eye_l{nearest_column(f, eye_lat, d.eye_x - 1.95), nearest_column(f, eye_lat, d.eye_x + 2.05),
             nearest_row(f, d.eye_y - 1.75), nearest_row(f, d.eye_y + 1.85)};
  if ((eye_l.r1 - eye_l.r0) % 2) --eye_l.r0;
  Hole eye_r{kColumns - eye_l.c1, kColumns - eye_l.c0, eye_l.r0, eye_l.r1};
  return {mouth, eye_r, eye_l};
}

// Head grid vertices, row by row, outside the holes, and the two poles.
void add_head_vertices(Builder& b, const std::array<Hole, 3>& holes) {
  FaceLayout& f = b.f;
  const FaceDimensions& d = f.dims;
  f.grid_vertex.assign(static_cast<size_t>(kRows * kColumns), -1);
  for (int r = 0; r < kRows; ++r) {
    const double v = f.row_angle[static_cast<size_t>(r)];
    for (int c = 0; c < kColumns; ++c) {
      bool inside = false;
      for (const Hole& h : holes) inside = inside || h.contains_vertex(c, r);
      if (inside) continue;
      const double u = f.column_angle[static_cast<size_t>(c)];
      const double x = d.head_radius_x * std::cos(v) * std::sin(u);
      const double y = d.head_center_y + d.head_radius_y * std::sin(v);
      const double ez = d.head_radius_z * std::cos(v) * std::cos(u);
      const double z = ez + relief_weight(ez) * face_relief(d, x, y);
      VertexInfo vi;
      vi.column = c;
      vi.row = r;
      f.grid_vertex[static_cast<size_t>(r * kColumns + c)] = b.add_vertex({x, y, z}, vi);
    }
  }
  f.pole_bottom = b.add_vertex({0.0, d.head_center_y - d.head_radius_y, 0.0}, VertexInfo{});
  f.pole_top = b.add_vertex({0.0, d.head_center_y + d.head_radius_y, 0.0}, VertexInfo{});
}

// Head grid quads and pole fans.
void add_head_faces(Builder& b, const std::array<Hole, 3>& holes) {
  FaceLayout& f = b.f;
  for (int r = 0; r + 1 < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      bool inside = false;
      for (const Hole& h : holes) inside = inside || h.contains_quad(c, r);
      if (inside) continue;
      const int c1 = (c + 1) % kColumns;
      auto at = [&](int cc, int rr) { return f.grid_vertex[static_cast<size_t>(rr * kColumns + cc)]; };
      b.add_quad(at(c, r), at(c1, r), at(c1, r + 1), at(c, r + 1));
    }
  }
  for (int c = 0; c < kColumns; ++c) {
    const int c1 = (c + 1) % kColumns;
    b.add_triangle(f.pole_bottom, f.grid_vertex[static_cast<size_t>(c1)], f.grid_vertex[static_cast<size_t>(c)]);
    const size_t top = static_cast<size_t>((kRows - 1) * kColumns);
    b.add_triangle(f.grid_vertex[top + static_cast<size_t>(c)], f.grid_vertex[top + static_cast<size_t>(c1)], f.pole_top);
  }
}

// The mouth: skin rings from the hole's border to the vermilion border, the lips, the cavity.
void add_mouth(Builder& b, const Hole& mouth) {
  FaceLayout& f = b.f;
  const FaceDimensions& d = f.dims;
  RingSet& rs = f.mouth;
  rs.rings.push_back(hole_border(f, mouth.c0, mouth.c1, mouth.r0, mouth.r1));
  rs.ring_size = static_cast<int>(rs.rings[0].size());
  const int n = rs.ring_size;
  const double cavity_z = f.head_z(0.0, d.mouth_y);
  // A lip ring's point at slot m: (x, y) and its depth offset from the surface.
  auto lip_point = [&](int ring, double s, bool upper) {
    const LipRing& lr = kLipRings[ring - kMouthVermilion0];
    const double sigma = 2.0 * s - 1.0, a = std::sqrt(std::max(0.0, 1.0 - sigma * sigma));
    const double x = lr.half_width * sigma;
    const double y = d.mouth_y + a * (upper ? lr.dy_upper : lr.dy_lower);
    const double off = lr.off_corner + std::pow(a, 0.8) * ((upper ? lr.off_upper : lr.off_lower) - lr.off_corner);
    const double z = ring < kMouthCavity1 ? f.head_z(x, y) + off : cavity_z - 0.12 * x * x + off;
    return Eigen::Vector3d(x, y, z);
  };
  auto lip_offset = [&](int ring, double s, bool upper) {
    const Eigen::Vector3d p = lip_point(ring, s, upper);
    return p.z() - f.head_z(p.x(), p.y());
  };
  for (int ring = 1; ring < kMouthRingCount; ++ring) {
    std::vector<int> ids;
    for (int m = 0; m < n; ++m) {
      double s;
      bool upper;
      slot_position(m, n, s, upper);
      Eigen::Vector3d p;
      if (ring < kMouthVermilion0) {
        const double t = static_cast<double>(ring) / kMouthVermilion0;
        const Eigen::Vector3d border = b.points[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])];
        const Eigen::Vector3d lip = lip_point(kMouthVermilion0, s, upper);
        p = (1.0 - t) * border + t * lip;
        p.z() = f.head_z(p.x(), p.y()) + t * t * lip_offset(kMouthVermilion0, s, upper);
      } else {
        p = lip_point(ring, s, upper);
      }
      VertexInfo vi;
      vi.part = Part::kMouth;
      vi.ring = ring;
      vi.slot = m;
      vi.s = s;
      vi.upper = upper;
      ids.push_back(b.add_vertex(p, vi));
    }
    rs.rings.push_back(std::move(ids));
  }
  for (int m = 0; m < n; ++m) {
    double s;
    bool upper;
    slot_position(m, n, s, upper);
    f.info[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])].ring = kMouthBorder;
    f.info[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])].slot = m;
    f.info[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])].s = s;
    f.info[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])].upper = upper;
  }
  VertexInfo cap;
  cap.part = Part::kMouthCap;
  cap.ring = kMouthRingCount;
  f.mouth_cap = b.add_vertex({0.0, d.mouth_y, cavity_z + kCavityCapOffset}, cap);
  for (int ring = 0; ring + 1 < kMouthRingCount; ++ring)
    b.join_rings(rs.rings[static_cast<size_t>(ring)], rs.rings[static_cast<size_t>(ring + 1)]);
  const auto& last = rs.rings.back();
  for (int m = 0; m < n; ++m) b.add_triangle(last[static_cast<size_t>(m)], f.mouth_cap, last[static_cast<size_t>((m + 1) % n)]);
}

// Eye e: orbit skin rings from the hole's border to the lid, lid rings on spheres around the eyeball
// center, the last one the eye opening's border.
void add_eye(Builder& b, const Hole& h, int e) {
  FaceLayout& f = b.f;
  const FaceDimensions& d = f.dims;
  const double side = e == 0 ? -1.0 : 1.0;
  // The eyeball's front sits 0.25 cm behind the head's ellipsoid (before the face's relief).
  const double base_z = d.head_radius_z * std::sqrt(1.0 - std::pow(d.eye_x / d.head_radius_x, 2) -
                                                    std::pow((d.eye_y - d.head_center_y) / d.head_radius_y, 2));
  const Eigen::Vector3d center(side * d.eye_x, d.eye_y, base_z - 0.25 - d.eyeball_radius);
  f.eye_center[static_cast<size_t>(e)] = center;
  RingSet& rs = f.eyes[static_cast<size_t>(e)];
  rs.rings.push_back(hole_border(f, h.c0, h.c1, h.r0, h.r1));
  rs.ring_size = static_cast<int>(rs.rings[0].size());
  const int n = rs.ring_size;
  auto lid_point = [&](int ring, double s, bool upper) {
    const LidRing& lr = kLidRings[ring - kEyeLid0];
    const double sigma = 2.0 * s - 1.0;
    const bool medial = sigma * side < 0.0;  // the nose is toward x = 0
    const double alpha = deg(medial ? lr.medial_deg : lr.lateral_deg) * sigma;
    const double beta = deg(upper ? lr.upper_deg : -lr.lower_deg) * lid_profile(sigma);
    const double radius = d.eyeball_radius + lr.gap;
    return Eigen::Vector3d(center + radius * Eigen::Vector3d(std::sin(alpha) * std::cos(beta), std::sin(beta),
                                                             std::cos(alpha) * std::cos(beta)));
  };
  for (int ring = 0; ring < kEyeRingCount; ++ring)
    f.eye_ring_radius[static_cast<size_t>(ring)] = ring >= kEyeLid0 ? d.eyeball_radius + kLidRings[ring - kEyeLid0].gap : 0.0;
  for (int ring = 1; ring < kEyeRingCount; ++ring) {
    std::vector<int> ids;
    for (int m = 0; m < n; ++m) {
      double s;
      bool upper;
      slot_position(m, n, s, upper);
      Eigen::Vector3d p;
      if (ring < kEyeLid0) {
        const double t = static_cast<double>(ring) / kEyeLid0;
        const Eigen::Vector3d border = b.points[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])];
        const Eigen::Vector3d lid = lid_point(kEyeLid0, s, upper);
        p = (1.0 - t) * border + t * lid;
        p.z() = (1.0 - t * t) * f.head_z(p.x(), p.y()) + t * t * lid.z();
      } else {
        p = lid_point(ring, s, upper);
      }
      VertexInfo vi;
      vi.part = Part::kEye;
      vi.ring = ring;
      vi.slot = m;
      vi.s = s;
      vi.upper = upper;
      vi.eye = e;
      ids.push_back(b.add_vertex(p, vi));
    }
    rs.rings.push_back(std::move(ids));
  }
  for (int m = 0; m < n; ++m) {
    double s;
    bool upper;
    slot_position(m, n, s, upper);
    VertexInfo& vi = f.info[static_cast<size_t>(rs.rings[0][static_cast<size_t>(m)])];
    vi.ring = kEyeBorder;
    vi.slot = m;
    vi.s = s;
    vi.upper = upper;
    vi.eye = e;
  }
  for (int ring = 0; ring + 1 < kEyeRingCount; ++ring)
    b.join_rings(rs.rings[static_cast<size_t>(ring)], rs.rings[static_cast<size_t>(ring + 1)]);
}

// Eyeball e: a sphere with its poles on the Z axis (the front pole is the pupil's center).
void add_eyeball(Builder& b, int e) {
  FaceLayout& f = b.f;
  const FaceDimensions& d = f.dims;
  const Eigen::Vector3d& center = f.eye_center[static_cast<size_t>(e)];
  VertexInfo vi;
  vi.part = Part::kEyeball;
  vi.eye = e;
  f.eyeball_begin[static_cast<size_t>(e)] = static_cast<int>(b.points.size());
  const int front = b.add_vertex(center + Eigen::Vector3d(0, 0, d.eyeball_radius), vi);
  std::vector<std::vector<int>> lat;
  for (int r = 1; r < kEyeballRows; ++r) {
    const double theta = kPi * r / kEyeballRows;
    std::vector<int> ids;
    for (int c = 0; c < kEyeballColumns; ++c) {
      const double phi = 2.0 * kPi * c / kEyeballColumns;
      ids.push_back(b.add_vertex(center + d.eyeball_radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                                              std::sin(theta) * std::sin(phi),
                                                                              std::cos(theta)),
                                 vi));
    }
    lat.push_back(std::move(ids));
  }
  const int back = b.add_vertex(center - Eigen::Vector3d(0, 0, d.eyeball_radius), vi);
  for (int c = 0; c < kEyeballColumns; ++c) {
    const size_t c0 = static_cast<size_t>(c), c1 = static_cast<size_t>((c + 1) % kEyeballColumns);
    b.add_triangle(front, lat[0][c0], lat[0][c1]);
    for (size_t r = 0; r + 1 < lat.size(); ++r) b.add_quad(lat[r][c0], lat[r + 1][c0], lat[r + 1][c1], lat[r][c1]);
    b.add_triangle(lat.back()[c0], back, lat.back()[c1]);
  }
  f.eyeball_count = static_cast<int>(b.points.size()) - f.eyeball_begin[static_cast<size_t>(e)];
}

// The built points and triangles as the layout's neutral and triangle matrices.
void store_mesh(Builder& b) {
  FaceLayout& f = b.f;
  f.neutral.resize(static_cast<Eigen::Index>(b.points.size()), 3);
  for (size_t i = 0; i < b.points.size(); ++i) f.neutral.row(static_cast<Eigen::Index>(i)) = b.points[i].transpose();
  f.triangles.resize(static_cast<Eigen::Index>(b.tris.size()), 3);
  for (size_t i = 0; i < b.tris.size(); ++i) f.triangles.row(static_cast<Eigen::Index>(i)) = b.tris[i].transpose();
}

}  // namespace

FaceLayout build_face_layout() {
  FaceLayout f;
  Builder b{f, {}, {}};
  grid_angles(f);
  const std::array<Hole, 3> holes = face_holes(f);
  add_head_vertices(b, holes);
  add_head_faces(b, holes);
  add_mouth(b, holes[0]);
  for (int e = 0; e < 2; ++e) add_eye(b, holes[static_cast<size_t>(1 + e)], e);
  f.skin_count = static_cast<int>(b.points.size());
  f.skin_triangle_count = static_cast<int>(b.tris.size());
  for (int e = 0; e < 2; ++e) add_eyeball(b, e);
  store_mesh(b);
  return f;
}

}  // namespace oris::importer::procedural
