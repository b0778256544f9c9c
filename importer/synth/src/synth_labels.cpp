// Per-triangle face labels for the procedural face and ICT-FaceKit (synth_labels.h).
#include "oris/synth/synth_labels.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "oris/importer/rig/ict_parts.h"
#include "oris/importer/rig/procedural_face_layout.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace oris::synth {

namespace {

using render::FaceLabel;
using render::label_value;

void finish(FaceLabeling& out, const Triangles& F) {
  int count = 0;
  for (int t = 0; t < F.rows(); ++t) count += out.labels[t] != kNotRendered;
  out.rendered.resize(count, 3);
  out.rendered_labels.resize(count);
  int r = 0;
  for (int t = 0; t < F.rows(); ++t) {
    if (out.labels[t] == kNotRendered) continue;
    out.rendered.row(r) = F.row(t);
    out.rendered_labels[r] = out.labels[t];
    ++r;
  }
}

// --- procedural -------------------------------------------------------------------------------------

bool is_procedural(const BlendshapeRig& rig, const procedural::FaceLayout& f) {
  if (rig.vertex_count() != f.vertex_count() || rig.triangles.rows() != f.triangles.rows()) return false;
  if (rig.triangles != f.triangles) return false;
  return (rig.neutral - f.neutral).cwiseAbs().maxCoeff() <= 1e-4;  // float32 rounding of a glb
}

FaceLabeling label_procedural(const BlendshapeRig& rig, const procedural::FaceLayout& f) {
  using procedural::Part;
  FaceLabeling out;
  out.preset = "procedural";
  const Triangles& F = rig.triangles;
  out.labels.resize(F.rows());
  auto is_upper = [&](const procedural::VertexInfo& vi, int ring_size) {
    return vi.upper && vi.slot != 0 && vi.slot != ring_size / 2;
  };
  for (int t = 0; t < F.rows(); ++t) {
    FaceLabel label = FaceLabel::skin;
    if (t >= f.skin_triangle_count) {
      label = FaceLabel::eyeball;
    } else {
      std::array<const procedural::VertexInfo*, 3> vi{};
      for (int k = 0; k < 3; ++k) vi[static_cast<size_t>(k)] = &f.info[static_cast<size_t>(F(t, k))];
      const bool mouth = std::all_of(vi.begin(), vi.end(), [](auto* v) { return v->part == Part::kMouth || v->part == Part::kMouthCap; });
      const bool eye = std::all_of(vi.begin(), vi.end(), [](auto* v) { return v->part == Part::kEye; });
      if (mouth) {
        const bool cap = std::any_of(vi.begin(), vi.end(), [](auto* v) { return v->part == Part::kMouthCap; });
        int ring_min = 1 << 30;
        bool upper = false;
        for (auto* v : vi) {
          if (v->part == Part::kMouth) ring_min = std::min(ring_min, v->ring);
          upper = upper || (v->part == Part::kMouth && is_upper(*v, f.mouth.ring_size));
        }
        if (cap || ring_min >= procedural::kMouthInner2)
          label = FaceLabel::mouth_interior;
        else if (ring_min >= procedural::kMouthVermilion0)
          label = upper ? FaceLabel::upper_lip : FaceLabel::lower_lip;
      } else if (eye) {
        int ring_min = 1 << 30;
        bool upper = false;
        for (auto* v : vi) {
          ring_min = std::min(ring_min, v->ring);
          upper = upper || is_upper(*v, f.eyes[static_cast<size_t>(v->eye)].ring_size);
        }
        if (ring_min >= procedural::kEyeLid0) label = upper ? FaceLabel::upper_lid : FaceLabel::lower_lid;
      }
    }
    out.labels[t] = label_value(label);
  }
  auto ends = [](const std::vector<int>& chain, bool with_middle) {
    OutlineEnds e;
    e.corner_minus_x = chain.front();
    e.corner_plus_x = chain.back();
    e.chain = chain;
    if (with_middle) {
      e.middle_index = static_cast<int>((chain.size() - 1) / 2);
      e.middle = chain[static_cast<size_t>(e.middle_index)];
    }
    return e;
  };
  out.outlines["lip_upper"] = ends(f.mouth.upper_chain(procedural::kMouthLipEdge), true);
  out.outlines["lip_lower"] = ends(f.mouth.lower_chain(procedural::kMouthLipEdge), true);
  for (int e = 0; e < 2; ++e) {
    const std::string side = e == 0 ? "R" : "L";
    out.outlines["lid_upper_" + side] = ends(f.eyes[static_cast<size_t>(e)].upper_chain(procedural::kEyeMarginInner), false);
    out.outlines["lid_lower_" + side] = ends(f.eyes[static_cast<size_t>(e)].lower_chain(procedural::kEyeMarginInner), false);
  }
  finish(out, F);
  return out;
}

// --- ICT-FaceKit -------------------------------------------------------------------------------------

// Side of an opening: +1 upper, -1 lower, for a point near it: its nearest opening vertex's chain.
struct OpeningSides {
  const Vertices* V = nullptr;
  ict::SplitLoop split;
  std::vector<int> loop;
  int side_of(const Eigen::Vector3d& p) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int v : loop) {
      const double d = (V->row(v).transpose() - p).squaredNorm();
      if (d < best_d) best_d = d, best = v;
    }
    if (best == split.corner_minus_x || best == split.corner_plus_x) return p.y() > (*V)(best, 1) ? 1 : -1;
    return std::find(split.upper.begin(), split.upper.end(), best) != split.upper.end() ? 1 : -1;
  }
};

OpeningSides sides_of(const Vertices& V, const std::vector<int>& loop) {
  OpeningSides s;
  s.V = &V;
  s.loop = loop;
  s.split = ict::split_at_corners(V, loop, nullptr);
  return s;
}

FaceLabeling label_ict(const BlendshapeRig& rig, const RigDescription& desc) {
  const Vertices& V = rig.neutral;
  const Triangles& F = rig.triangles;
  const double cm = 0.01 / desc.unit_m;
  const ict::FaceOpenings openings = ict::find_face_openings(rig);
  const OpeningSides mouth = sides_of(V, openings.mouth);
  const std::array<OpeningSides, 2> eyes = {sides_of(V, openings.eye_R), sides_of(V, openings.eye_L)};

  // Vertex roles: 0 none, 1 lip, 2 lid of eye R, 3 lid of eye L.
  std::vector<char> role(static_cast<size_t>(V.rows()), 0);
  for (int v = ict::kFace.first; v <= ict::kFace.last; ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (ict::distance_to_loop(V, openings.mouth, p) <= 1.0 * cm) role[static_cast<size_t>(v)] = 1;
    else if (ict::distance_to_loop(V, openings.eye_R, p) <= 0.6 * cm) role[static_cast<size_t>(v)] = 2;
    else if (ict::distance_to_loop(V, openings.eye_L, p) <= 0.6 * cm) role[static_cast<size_t>(v)] = 3;
  }
  for (const char* lip : {"lip_upper", "lip_lower"})
    if (auto it = desc.contours.find(lip); it != desc.contours.end())
      for (const ContourCandidate& c : it->second.candidates)
        for (int v : c.vertices)
          if (ict::kMouthSocket.contains(v)) role[static_cast<size_t>(v)] = 1;
  for (int v = ict::kEyeSocketR.first; v <= ict::kEyeSocketR.last; ++v) role[static_cast<size_t>(v)] = 2;
  for (int v = ict::kEyeSocketL.first; v <= ict::kEyeSocketL.last; ++v) role[static_cast<size_t>(v)] = 3;

  // Upper or lower: spread over the lip (lid) vertices along mesh edges from the opening's upper and
  // lower chains (corners excluded), so each vertex takes the side of the chain nearest along the surface.
  std::vector<std::vector<int>> adjacency(static_cast<size_t>(V.rows()));
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      adjacency[static_cast<size_t>(F(t, k))].push_back(F(t, (k + 1) % 3));
      adjacency[static_cast<size_t>(F(t, (k + 1) % 3))].push_back(F(t, k));
    }
  std::vector<int> side(static_cast<size_t>(V.rows()), 0);  // +1 upper, -1 lower, 0 unknown
  // Seeds: the opening's chains and every candidate's (corners excluded), so the upper/lower split of
  // the lips and lids follows the candidates' corners out from the opening; hop counts alone bend it
  // away from the corner where the two sides' triangulations differ.
  auto seed_candidates = [&](const char* upper, const char* lower, char which, std::deque<int>& queue) {
    for (const auto& [name, value] : {std::pair<const char*, int>{upper, 1}, {lower, -1}})
      if (auto it = desc.contours.find(name); it != desc.contours.end())
        for (const ContourCandidate& c : it->second.candidates)
          for (size_t i = 1; i + 1 < c.vertices.size(); ++i) {
            const int v = c.vertices[i];
            if (role[static_cast<size_t>(v)] != which || side[static_cast<size_t>(v)] != 0) continue;
            side[static_cast<size_t>(v)] = value;
            queue.push_back(v);
          }
  };
  auto spread = [&](const ict::SplitLoop& split, char which) {
    std::deque<int> queue;
    for (const auto& [chain, value] : {std::pair<const std::vector<int>*, int>{&split.upper, 1}, {&split.lower, -1}})
      for (size_t i = 1; i + 1 < chain->size(); ++i) {
        side[static_cast<size_t>((*chain)[i])] = value;
        queue.push_back((*chain)[i]);
      }
    if (which == 1) seed_candidates("lip_upper", "lip_lower", which, queue);
    if (which == 2) seed_candidates("lid_upper_R", "lid_lower_R", which, queue);
    if (which == 3) seed_candidates("lid_upper_L", "lid_lower_L", which, queue);
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop_front();
      for (int w : adjacency[static_cast<size_t>(v)])
        if (role[static_cast<size_t>(w)] == which && side[static_cast<size_t>(w)] == 0) {
          side[static_cast<size_t>(w)] = side[static_cast<size_t>(v)];
          queue.push_back(w);
        }
    }
  };
  for (int v : openings.mouth) role[static_cast<size_t>(v)] = 1;
  spread(mouth.split, 1);
  spread(eyes[0].split, 2);
  spread(eyes[1].split, 3);
  // A triangle with vertices on both sides straddles the split beyond the corners: skin, so the upper
  // and lower labels never share an edge on one surface and meet only where the two sides touch or
  // overlap (a roto artist's inner-lip and lid lines end at the corners).
  auto straddles = [&](int a, int b, int c) {
    const int lo = std::min({side[static_cast<size_t>(a)], side[static_cast<size_t>(b)], side[static_cast<size_t>(c)]});
    const int hi = std::max({side[static_cast<size_t>(a)], side[static_cast<size_t>(b)], side[static_cast<size_t>(c)]});
    return lo < 0 && hi > 0;
  };
  auto upper_side = [&](int a, int b, int c, const OpeningSides& opening, const Eigen::Vector3d& centroid) {
    const int sum = side[static_cast<size_t>(a)] + side[static_cast<size_t>(b)] + side[static_cast<size_t>(c)];
    return sum != 0 ? sum > 0 : opening.side_of(centroid) > 0;
  };

  FaceLabeling out;
  out.preset = "ict";
  out.labels.resize(F.rows());
  constexpr ict::VertexRange kGumsTongue{14062, 17038}, kTeeth{17039, 21450};
  constexpr int kFirstOverlay = 24591;  // lacrimal fluid, eye blend, eye occlusion, eyelashes
  for (int t = 0; t < F.rows(); ++t) {
    const int a = F(t, 0), b = F(t, 1), c = F(t, 2);
    const Eigen::Vector3d centroid = (V.row(a) + V.row(b) + V.row(c)).transpose() / 3.0;
    const char ra = role[static_cast<size_t>(a)], rb = role[static_cast<size_t>(b)], rc = role[static_cast<size_t>(c)];
    const bool all_same = ra != 0 && ra == rb && rb == rc;
    FaceLabel label = FaceLabel::skin;
    if (a >= kFirstOverlay) {
      out.labels[t] = kNotRendered;
      continue;
    }
    if (ict::kEyeballL.contains(a) || ict::kEyeballR.contains(a)) {
      label = FaceLabel::eyeball;
    } else if (kTeeth.contains(a)) {
      label = FaceLabel::teeth;
    } else if (kGumsTongue.contains(a)) {
      label = FaceLabel::mouth_interior;
    } else if (all_same && ra != 0 && straddles(a, b, c)) {
      label = FaceLabel::skin;
    } else if (all_same && ra == 1) {
      label = upper_side(a, b, c, mouth, centroid) ? FaceLabel::upper_lip : FaceLabel::lower_lip;
    } else if (ict::kMouthSocket.contains(a)) {
      label = FaceLabel::mouth_interior;
    } else if (all_same && (ra == 2 || ra == 3)) {
      label = upper_side(a, b, c, eyes[static_cast<size_t>(ra - 2)], centroid) ? FaceLabel::upper_lid : FaceLabel::lower_lid;
    }
    out.labels[t] = label_value(label);
  }
  auto ends = [&](const OpeningSides& s, const std::vector<int>* chain, bool with_middle) {
    OutlineEnds e;
    e.corner_minus_x = s.split.corner_minus_x;
    e.corner_plus_x = s.split.corner_plus_x;
    e.chain = *chain;
    if (with_middle) {
      const double x_middle = 0.5 * (V(e.corner_minus_x, 0) + V(e.corner_plus_x, 0));
      e.middle_index = ict::middle_index(V, *chain, x_middle);
      e.middle = (*chain)[static_cast<size_t>(e.middle_index)];
    }
    return e;
  };
  out.outlines["lip_upper"] = ends(mouth, &mouth.split.upper, true);
  out.outlines["lip_lower"] = ends(mouth, &mouth.split.lower, true);
  for (int e = 0; e < 2; ++e) {
    const std::string side = e == 0 ? "R" : "L";
    const OpeningSides& eye = eyes[static_cast<size_t>(e)];
    out.outlines["lid_upper_" + side] = ends(eye, &eye.split.upper, false);
    out.outlines["lid_lower_" + side] = ends(eye, &eye.split.lower, false);
  }
  finish(out, F);
  return out;
}

}  // namespace

FaceLabeling label_face(const BlendshapeRig& rig, const RigDescription& desc, const std::string& file) {
  if (rig.vertex_count() == ict::kVertexCount) return label_ict(rig, desc);
  const procedural::FaceLayout layout = procedural::build_face_layout();
  if (is_procedural(rig, layout)) return label_procedural(rig, layout);
  throw InputError(file, "mesh",
                   "the procedural face or ICT-FaceKit (oris synth labels lips, lids, eyeballs and the mouth interior "
                   "only on these presets), got a rig of " + std::to_string(rig.vertex_count()) + " vertices");
}

}  // namespace oris::synth
