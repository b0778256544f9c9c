// The procedural face's 60 blendshapes: the 52 ARKit shapes and 8 more, each a smooth deformation of
// its own region (compact bumps, rotations of the jaw and the lips, lids sliding on their spheres).
// Eyeballs are rigid: no shape moves them.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Geometry>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/rig/procedural_face_layout.h"

namespace oris::importer::procedural {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double deg(double d) { return d * kPi / 180.0; }

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// A compact smooth bump around (cx, cy) with radii (rx, ry): (1 - r^2)^3 inside, 0 outside.
double bump(double x, double y, double cx, double rx, double cy, double ry) {
  const double r2 = (x - cx) * (x - cx) / (rx * rx) + (y - cy) * (y - cy) / (ry * ry);
  return r2 >= 1.0 ? 0.0 : (1.0 - r2) * (1.0 - r2) * (1.0 - r2);
}

// A per-ring weight for the mouth (index = mouth ring, the last entry the cavity's cap).
using MouthTable = std::array<double, kMouthRingCount + 1>;

// Per-vertex fields the shapes share, computed once from the neutral.
struct Fields {
  const FaceLayout& f;
  std::vector<double> skin;   // how much a skin bump moves the vertex: 1 on the skin, 0 on lids and deep in the mouth
  std::vector<double> lower;  // 0 above the mouth line, 1 below it (the lower lip, the chin), smooth
  std::vector<double> jaw;    // how much the vertex follows the jaw
  std::vector<double> lip_a;  // the lip's fullness along the mouth: 1 in the middle, 0 at the corners

  explicit Fields(const FaceLayout& layout) : f(layout) {
    const int n = f.vertex_count();
    skin.assign(static_cast<size_t>(n), 0.0);
    lower.assign(static_cast<size_t>(n), 0.0);
    jaw.assign(static_cast<size_t>(n), 0.0);
    lip_a.assign(static_cast<size_t>(n), 0.0);
    const FaceDimensions& d = f.dims;
    // Skin weight of each mouth ring: full on the lips, fading into the cavity.
    const MouthTable mouth_skin = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0.7, 0.5, 0.3, 0.12, 0, 0, 0, 0};
    const double eye_skin[kEyeRingCount] = {1.0, 0.55, 0.2, 0, 0, 0, 0, 0};
    for (int v = 0; v < n; ++v) {
      const VertexInfo& vi = f.info[static_cast<size_t>(v)];
      const Eigen::Vector3d p = f.neutral.row(v).transpose();
      const size_t iv = static_cast<size_t>(v);
      // Below the mouth line on the skin; on the lips and in the cavity, which half of the ring.
      const double width = 0.9 + 0.7 * std::max(0.0, std::abs(p.x()) - 2.8);
      const double lower_skin = smoothstep(0.0, 1.0, 0.5 + (d.mouth_y - p.y()) / width);
      const double front = smoothstep(0.5, 3.0, p.z());
      const double neck = smoothstep(-12.6, -9.5, p.y());
      const double sigma = 2.0 * vi.s - 1.0;
      const double a = std::sqrt(std::max(0.0, 1.0 - sigma * sigma));
      const double lower_ring = 0.5 - 0.5 * std::clamp((vi.upper ? a * a : -a * a) / 0.5, -1.0, 1.0);
      switch (vi.part) {
        case Part::kHead:
          skin[iv] = front;
          lower[iv] = lower_skin;
          jaw[iv] = lower_skin * smoothstep(0.0, 6.5, p.z()) * neck;
          break;
        case Part::kMouth: {
          skin[iv] = mouth_skin[static_cast<size_t>(vi.ring)];
          const double t = std::min(1.0, static_cast<double>(vi.ring) / kMouthVermilion0);
          lower[iv] = (1.0 - t) * lower_skin + t * lower_ring;
          jaw[iv] = lower[iv];
          lip_a[iv] = a;
          break;
        }
        case Part::kMouthCap:
          lower[iv] = jaw[iv] = 0.5;
          break;
        case Part::kEye:
          skin[iv] = eye_skin[vi.ring];
          break;
        case Part::kEyeball:
          break;
      }
    }
  }

  // A mouth mask: `table` on the lip and cavity rings (and the cap), `grid(p)` on the head, the two
  // blended across the skin rings between the mouth's border and the vermilion border.
  double mouth_mask(int v, const MouthTable& table, const std::function<double(const Eigen::Vector3d&)>& grid) const {
    const VertexInfo& vi = f.info[static_cast<size_t>(v)];
    const Eigen::Vector3d p = f.neutral.row(v).transpose();
    if (vi.part == Part::kMouthCap) return table[kMouthRingCount];
    if (vi.part == Part::kHead || (vi.part == Part::kMouth && vi.ring == kMouthBorder)) return grid(p);
    if (vi.part != Part::kMouth) return 0.0;
    if (vi.ring >= kMouthVermilion0) return table[static_cast<size_t>(vi.ring)];
    const double t = static_cast<double>(vi.ring) / kMouthVermilion0;
    return (1.0 - t) * grid(p) + t * table[kMouthVermilion0];
  }
};

double zero_grid(const Eigen::Vector3d&) { return 0.0; }

// The shapes being built, in order.
struct ShapeSet {
  explicit ShapeSet(const FaceLayout& f) : layout(f), fields(f) {}

  void add(const std::string& name, const std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>& delta) {
    Vertices d(layout.vertex_count(), 3);  // every row written once: the skin's here, the eyeballs' zero
    for (int v = 0; v < layout.skin_count; ++v) d.row(v) = delta(v, layout.neutral.row(v).transpose()).transpose();
    d.bottomRows(layout.vertex_count() - layout.skin_count).setZero();
    names.push_back(name);
    deltas.push_back(std::move(d));
  }

  const FaceLayout& layout;
  Fields fields;
  std::vector<std::string> names;
  std::vector<Vertices> deltas;  // #V x 3 each, cm
};

// The jaw's rotation about the hinge axis (+X) by `angle` radians, applied to p.
Eigen::Vector3d rotate_about_x(const Eigen::Vector3d& p, double y0, double z0, double angle) {
  const double dy = p.y() - y0, dz = p.z() - z0, c = std::cos(angle), s = std::sin(angle);
  return {p.x(), y0 + dy * c - dz * s, z0 + dy * s + dz * c};
}

// The pieces the shapes are made of (the fields' weights, bumps on the skin, lid motion on the eye
// spheres, the jaw's rotation, lip rolls), and the shapes they make, added to the set region by region.
class FaceShapeBuilder {
 public:
  explicit FaceShapeBuilder(ShapeSet& s) : set(s), f(s.layout), fl(s.fields), d(f.dims), ym(d.mouth_y) {}
  FaceShapeBuilder(const FaceShapeBuilder&) = delete;
  FaceShapeBuilder& operator=(const FaceShapeBuilder&) = delete;

  void add_brows_eyes_cheeks_nose();
  void add_jaw();
  void add_mouth();
  void add_more();

 private:
  using Delta = std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>;

  double skin(int v) const { return fl.skin[static_cast<size_t>(v)]; }
  double lower(int v) const { return fl.lower[static_cast<size_t>(v)]; }
  double upper(int v) const { return 1.0 - fl.lower[static_cast<size_t>(v)]; }
  double jaw(int v) const { return fl.jaw[static_cast<size_t>(v)]; }
  // A bump on the skin: displacement `disp` times the bump's weight.
  Delta skin_bump(double cx, double rx, double cy, double ry, Eigen::Vector3d disp) const {
    return [=, &fl = fl](int v, const Eigen::Vector3d& p) -> Eigen::Vector3d {
      return fl.skin[static_cast<size_t>(v)] * bump(p.x(), p.y(), cx, rx, cy, ry) * disp;
    };
  }
  static Delta sum(Delta a, Delta b) { return [a, b](int v, const Eigen::Vector3d& p) { return Eigen::Vector3d(a(v, p) + b(v, p)); }; }
  static Eigen::Vector3d mirror(double side, Eigen::Vector3d disp) { return Eigen::Vector3d(side * disp.x(), disp.y(), disp.z()); }

  // --- The eyes: lid vertices move on their spheres around the eyeball center. ---------------------
  // Elevation changes (degrees, times the lid profile so the canthi stay) of the upper and lower lid,
  // and an azimuth change (degrees, + toward +X).
  Delta lids(int eye, double upper_deg, double lower_deg, double azimuth_deg) const {
    // Ring weights of the upper and lower lid's motion (0 at the hole's border, 1 at the margin).
    const double lid_weight[kEyeRingCount] = {0.0, 0.06, 0.18, 0.3, 0.55, 0.8, 1.0, 1.0};
    return [=, &f = f](int v, const Eigen::Vector3d& p) -> Eigen::Vector3d {
      const VertexInfo& vi = f.info[static_cast<size_t>(v)];
      if (vi.part != Part::kEye || vi.eye != eye) return Eigen::Vector3d::Zero();
      const double sigma = 2.0 * vi.s - 1.0;
      const double w = lid_weight[vi.ring] * lid_profile(sigma);
      const Eigen::Vector3d q = p - f.eye_center[static_cast<size_t>(eye)];
      const double r = q.norm(), alpha = std::atan2(q.x(), q.z()), beta = std::asin(q.y() / r);
      const double a = alpha + w * deg(azimuth_deg), b = beta + w * deg(vi.upper ? upper_deg : lower_deg);
      const Eigen::Vector3d moved(r * std::sin(a) * std::cos(b), r * std::sin(b), r * std::cos(a) * std::cos(b));
      return moved - q;
    };
  }
  static constexpr int kR = 0, kL = 1;

  // --- The lips: a roll about an axis along X inside the lip. --------------------------------------
  Delta roll(bool upper_lip, double angle_deg, double lift) const {
    const MouthTable roll_table = {0, 0, 0, 0, 0.35, 0.65, 0.9, 1, 1, 1, 1, 1, 0.7, 0.4, 0.1, 0, 0, 0, 0, 0};
    return [=, &f = f, &fl = fl, ym = ym](int v, const Eigen::Vector3d& p) -> Eigen::Vector3d {
      const VertexInfo& vi = f.info[static_cast<size_t>(v)];
      if (vi.part != Part::kMouth) return Eigen::Vector3d::Zero();
      const double half = upper_lip ? 1.0 - fl.lower[static_cast<size_t>(v)] : fl.lower[static_cast<size_t>(v)];
      const double a = fl.lip_a[static_cast<size_t>(v)];
      const double w = half * fl.mouth_mask(v, roll_table, zero_grid) * std::sqrt(a);
      if (w == 0.0) return Eigen::Vector3d(Eigen::Vector3d::Zero());
      const double pivot_y = ym + (upper_lip ? 0.5 : -0.55) * a;
      const double pivot_z = f.head_z(p.x(), pivot_y) - 0.15;
      return rotate_about_x(p, pivot_y, pivot_z, w * deg(angle_deg)) - p + Eigen::Vector3d(0, w * lift, 0);
    };
  }
  std::function<double(const Eigen::Vector3d&)> around_mouth(double rx, double ry, double amount) const {
    return [rx, ry, amount, ym = ym](const Eigen::Vector3d& p) { return amount * bump(p.x(), p.y(), 0.0, rx, ym, ry); };
  }

  ShapeSet& set;
  const FaceLayout& f;
  const Fields& fl;
  const FaceDimensions& d;
  const double ym;

  // --- The jaw: a rotation about the hinge, weighted by the jaw field. -----------------------------
  const double jaw_angle = deg(20.0);
  const Delta jaw_open = [this](int v, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    if (jaw(v) == 0.0) return Eigen::Vector3d(Eigen::Vector3d::Zero());
    return rotate_about_x(p, d.jaw_hinge_y, d.jaw_hinge_z, jaw(v) * jaw_angle) - p;
  };
  const MouthTable lips_table = {0, 0, 0, 0, 0.85, 1, 1, 1, 1, 1, 1, 1, 0.8, 0.6, 0.35, 0.15, 0, 0, 0, 0};
};

// ARKit's 52, in ARKit's order: the brows, the eyes, the cheeks and the nose.
void FaceShapeBuilder::add_brows_eyes_cheeks_nose() {

  set.add("browInnerUp", sum(skin_bump(1.2, 1.8, 3.4, 1.5, {0, 0.55, 0.05}), skin_bump(-1.2, 1.8, 3.4, 1.5, {0, 0.55, 0.05})));
  set.add("browDown_L", skin_bump(2.8, 2.3, 3.3, 1.5, {-0.15, -0.45, 0.12}));
  set.add("browDown_R", skin_bump(-2.8, 2.3, 3.3, 1.5, {0.15, -0.45, 0.12}));
  set.add("browOuterUp_L", skin_bump(4.6, 2.0, 3.2, 1.5, {0.05, 0.5, 0.0}));
  set.add("browOuterUp_R", skin_bump(-4.6, 2.0, 3.2, 1.5, {-0.05, 0.5, 0.0}));
  set.add("eyeLookUp_L", lids(kL, 7.0, 5.0, 0.0));
  set.add("eyeLookUp_R", lids(kR, 7.0, 5.0, 0.0));
  set.add("eyeLookDown_L", lids(kL, -12.0, -5.0, 0.0));
  set.add("eyeLookDown_R", lids(kR, -12.0, -5.0, 0.0));
  set.add("eyeLookIn_L", lids(kL, 0.0, 0.0, -6.0));   // the left eye looks in toward -X (the nose)
  set.add("eyeLookIn_R", lids(kR, 0.0, 0.0, 6.0));
  set.add("eyeLookOut_L", lids(kL, 0.0, 0.0, 6.0));
  set.add("eyeLookOut_R", lids(kR, 0.0, 0.0, -6.0));
  // The upper lid's opening border (23.5 degrees above the eyeball's center at rest) closes over the
  // eyeball down to 11.3 degrees below it; the lower one (15.5 below) rises 4 to meet it.
  set.add("eyeBlink_L", lids(kL, -(23.5 + 11.3), 4.0, 0.0));
  set.add("eyeBlink_R", lids(kR, -(23.5 + 11.3), 4.0, 0.0));
  set.add("eyeSquint_L", sum(lids(kL, -4.0, 8.0, 0.0), skin_bump(3.2, 2.0, -0.2, 1.2, {0, 0.25, 0.1})));
  set.add("eyeSquint_R", sum(lids(kR, -4.0, 8.0, 0.0), skin_bump(-3.2, 2.0, -0.2, 1.2, {0, 0.25, 0.1})));
  set.add("eyeWide_L", lids(kL, 10.0, -4.0, 0.0));
  set.add("eyeWide_R", lids(kR, 10.0, -4.0, 0.0));
  set.add("cheekPuff", sum(skin_bump(4.2, 2.4, -5.0, 2.6, {0.75, 0, 0.3}), skin_bump(-4.2, 2.4, -5.0, 2.6, {-0.75, 0, 0.3})));
  set.add("cheekSquint_L", sum(skin_bump(3.4, 1.9, -0.5, 1.3, {0, 0.35, 0.12}), lids(kL, 0.0, 4.0, 0.0)));
  set.add("cheekSquint_R", sum(skin_bump(-3.4, 1.9, -0.5, 1.3, {0, 0.35, 0.12}), lids(kR, 0.0, 4.0, 0.0)));
  for (const double side : {1.0, -1.0}) {
    set.add(side > 0 ? "noseSneer_L" : "noseSneer_R",
            sum(skin_bump(side * 1.05, 1.0, -2.3, 1.3, mirror(side, {0.05, 0.38, 0.05})),
                skin_bump(side * 1.0, 0.9, 0.2, 1.2, {0, 0.12, -0.05})));
  }
}

// The jaw.
void FaceShapeBuilder::add_jaw() {
  set.add("jawOpen", jaw_open);
  set.add("jawForward", [&](int v, const Eigen::Vector3d&) { return Eigen::Vector3d(0, 0, 0.6 * jaw(v)); });
  set.add("jawLeft", [&](int v, const Eigen::Vector3d&) { return Eigen::Vector3d(0.7 * jaw(v), 0, 0); });
  set.add("jawRight", [&](int v, const Eigen::Vector3d&) { return Eigen::Vector3d(-0.7 * jaw(v), 0, 0); });
}

// The mouth and the tongue.
void FaceShapeBuilder::add_mouth() {
  // Funnel: the lips open into an O and flare forward; pucker: they push forward, pressed and narrow.
  set.add("mouthFunnel", sum(roll(true, -20.0, 0.0), [&, roll_lower = roll(false, 20.0, 0.0)](int v, const Eigen::Vector3d& p) {
            const double w = fl.mouth_mask(v, lips_table, around_mouth(4.5, 3.2, 0.3));
            const double open = (upper(v) - lower(v)) * 0.35 * fl.lip_a[static_cast<size_t>(v)];
            return Eigen::Vector3d(roll_lower(v, p) + w * Eigen::Vector3d(-0.3 * p.x() / 2.5, open, 0.45));
          }));
  set.add("mouthPucker", [&](int v, const Eigen::Vector3d& p) {
    const double w = fl.mouth_mask(v, lips_table, around_mouth(4.8, 3.4, 0.35));
    return Eigen::Vector3d(w * Eigen::Vector3d(-0.6 * p.x() / 2.5, -0.2 * (p.y() - ym), 0.65));
  });
  const auto mouth_shift = [&](double side) -> Delta {
    return [&, side](int v, const Eigen::Vector3d& p) {
      return Eigen::Vector3d(skin(v) * bump(p.x(), p.y(), 0.0, 4.3, ym, 2.7) * Eigen::Vector3d(side * 0.8, 0, -0.05));
    };
  };
  set.add("mouthLeft", mouth_shift(1.0));
  set.add("mouthRight", mouth_shift(-1.0));
  set.add("mouthRollUpper", roll(true, 70.0, 0.25));
  set.add("mouthRollLower", roll(false, -70.0, -0.25));
  set.add("mouthShrugUpper", [&](int v, const Eigen::Vector3d& p) {
    return Eigen::Vector3d(upper(v) * skin(v) * bump(p.x(), p.y(), 0, 3.4, ym + 0.4, 1.9) * Eigen::Vector3d(0, 0.25, 0.15));
  });
  set.add("mouthShrugLower", [&](int v, const Eigen::Vector3d& p) {
    return Eigen::Vector3d(lower(v) * skin(v) *
                           (bump(p.x(), p.y(), 0, 3.2, ym - 0.8, 1.9) * Eigen::Vector3d(0, 0.3, 0.2) +
                            bump(p.x(), p.y(), 0, 2.4, -9.3, 2.0) * Eigen::Vector3d(0, 0.25, 0.15)));
  });
  // mouthClose: the lips close while the jaw is open (it undoes jawOpen on the lower lip).
  const MouthTable close_table = {0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0.6, 0.3, 0, 0, 0, 0};
  set.add("mouthClose", [&](int v, const Eigen::Vector3d& p) {
    const double w = lower(v) * fl.mouth_mask(v, close_table, zero_grid);
    return w == 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(-w * jaw_open(v, p));
  });
  for (const double side : {1.0, -1.0}) {
    const bool left = side > 0;
    const double xc = side * 2.5;
    set.add(left ? "mouthSmile_L" : "mouthSmile_R",
            sum(skin_bump(xc, 2.8, ym, 2.6, mirror(side, {0.6, 0.8, -0.4})),
                skin_bump(side * 3.3, 2.0, -3.8, 1.8, mirror(side, {0.1, 0.25, 0.2}))));
  }
  for (const double side : {1.0, -1.0})
    set.add(side > 0 ? "mouthFrown_L" : "mouthFrown_R", skin_bump(side * 2.5, 2.6, ym - 0.3, 2.4, mirror(side, {0.1, -0.6, -0.1})));
  for (const double side : {1.0, -1.0})
    set.add(side > 0 ? "mouthDimple_L" : "mouthDimple_R", skin_bump(side * 2.8, 1.5, ym, 1.4, mirror(side, {0.15, 0.05, -0.45})));
  for (const double side : {1.0, -1.0}) {
    set.add(side > 0 ? "mouthUpperUp_L" : "mouthUpperUp_R", [&, side](int v, const Eigen::Vector3d& p) {
      return Eigen::Vector3d(upper(v) * skin(v) * bump(p.x(), p.y(), side * 1.2, 2.2, ym + 0.6, 1.8) * Eigen::Vector3d(0, 0.55, 0.1));
    });
  }
  for (const double side : {1.0, -1.0}) {
    set.add(side > 0 ? "mouthLowerDown_L" : "mouthLowerDown_R", [&, side](int v, const Eigen::Vector3d& p) {
      return Eigen::Vector3d(lower(v) * skin(v) * bump(p.x(), p.y(), side * 1.2, 2.3, ym - 0.7, 2.0) * Eigen::Vector3d(0, -0.55, 0.05));
    });
  }
  for (const double side : {1.0, -1.0}) {
    // The lips press together and flatten (their forward bulge shrinks).
    set.add(side > 0 ? "mouthPress_L" : "mouthPress_R", [&, side](int v, const Eigen::Vector3d& p) {
      const double w = fl.mouth_mask(v, lips_table, zero_grid) * bump(p.x(), p.y(), side * 1.3, 2.2, ym, 1.6);
      if (w == 0.0) return Eigen::Vector3d(Eigen::Vector3d::Zero());
      const double bulge = std::max(0.0, p.z() - f.head_z(p.x(), p.y()));
      return Eigen::Vector3d(w * Eigen::Vector3d(0, 0.1 * (lower(v) - upper(v)), -0.6 * bulge - 0.08));
    });
  }
  for (const double side : {1.0, -1.0})
    set.add(side > 0 ? "mouthStretch_L" : "mouthStretch_R", skin_bump(side * 2.6, 3.2, ym - 0.4, 3.0, mirror(side, {0.55, -0.4, -0.15})));
  // tongueOut: there is no tongue mesh; the cavity's floor pushes forward through the parted lips.
  const MouthTable floor_table = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.1, 0.25, 0.45, 0.75, 0.95, 1, 0.8, 0.6, 0.45};
  set.add("tongueOut", [&](int v, const Eigen::Vector3d& p) {
    const double floor = fl.mouth_mask(v, floor_table, zero_grid);
    const double lip = fl.mouth_mask(v, lips_table, zero_grid) * (1.0 - floor);
    return Eigen::Vector3d(lower(v) * (floor * Eigen::Vector3d(0, 0.45, 1.4) + lip * Eigen::Vector3d(0, -0.2, 0.3)) +
                           0.35 * jaw_open(v, p));
  });
}

// Eight more that real rigs have.
void FaceShapeBuilder::add_more() {
  set.add("mouthRollOutUpper", roll(true, -40.0, 0.0));
  set.add("mouthRollOutLower", roll(false, 40.0, 0.0));
  set.add("cheekRaiser_L", skin_bump(3.3, 2.2, -3.0, 2.2, {0.1, 0.35, 0.25}));
  set.add("cheekRaiser_R", skin_bump(-3.3, 2.2, -3.0, 2.2, {-0.1, 0.35, 0.25}));
  set.add("nostrilDilate_L", skin_bump(1.05, 0.95, -2.9, 0.8, {0.2, 0.02, 0.05}));
  set.add("nostrilDilate_R", skin_bump(-1.05, 0.95, -2.9, 0.8, {-0.2, 0.02, 0.05}));
  set.add("lipsPart", [&](int v, const Eigen::Vector3d& p) {
    const double w = fl.mouth_mask(v, lips_table, zero_grid) * bump(p.x(), 0.0, 0.0, 3.0, 0.0, 1.0);
    return Eigen::Vector3d(w * Eigen::Vector3d(0, 0.2 * upper(v) - 0.25 * lower(v), 0));
  });
  set.add("jawClench", sum(skin_bump(5.6, 1.6, -5.5, 2.2, {0.3, 0, 0.05}), skin_bump(-5.6, 1.6, -5.5, 2.2, {-0.3, 0, 0.05})));
}

}  // namespace

void build_face_shapes(const FaceLayout& f, std::vector<std::string>& names, std::vector<Vertices>& deltas) {
  ShapeSet set(f);
  {
    FaceShapeBuilder shapes(set);
    // ARKit's 52, in ARKit's order, then eight more.
    shapes.add_brows_eyes_cheeks_nose();
    shapes.add_jaw();
    shapes.add_mouth();
    shapes.add_more();
  }
  names = std::move(set.names);
  deltas = std::move(set.deltas);
}

}  // namespace oris::importer::procedural

namespace oris::importer {

BlendshapeRig make_procedural_face() {
  procedural::FaceLayout layout = procedural::build_face_layout();
  BlendshapeRig rig;
  procedural::build_face_shapes(layout, rig.shape_names, rig.deltas);
  rig.neutral = std::move(layout.neutral);
  rig.triangles = std::move(layout.triangles);
  rig.unit_m = 0.01;
  return rig;
}

}  // namespace oris::importer
