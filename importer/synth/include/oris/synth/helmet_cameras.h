// The default helmet-mounted camera rig (HMC) for synthetic captures: two 1920x1080 cameras with wide
// lenses like a real head-mounted camera's, mounted left and right in front of the mouth about 17 cm
// away, aimed at the face. `oris synth --cameras FILE.json` replaces it.
//
// The lens: focal length 850 px on a 1920x1080 image, a field of view of about 97 x 65 degrees (a
// 2.4 mm lens on a 1/2.3" sensor, or 3.6 mm on 2/3": the short, wide lenses real HMCs carry so that the
// whole face fits at 15 to 20 cm). Pinhole, no distortion (captures are undistorted, formats.md).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::synth {

inline constexpr int kHelmetWidth = 1920, kHelmetHeight = 1080;  // pixels
inline constexpr double kHelmetFocalPx = 850.0;                  // pixels
inline constexpr double kHelmetDistanceCm = 17.0;                // camera centre to mouth centre
inline constexpr double kHelmetSideCm = 7.0, kHelmetBelowCm = 2.0;

// Rig-space centre of the mouth: the centroid of the lips' first candidates on the neutral (falls back
// to the "mouth" region, then to the mesh centroid). Rig units.
Eigen::Vector3d mouth_center(const importer::BlendshapeRig& rig, const importer::RigDescription& desc);

// hmc_left (on the actor's left, +X) and hmc_right, for a face looking down +Z with +Y up: 1920x1080,
// focal length 850 px, 17 cm from the mouth, 7 cm to the side and 2 cm below it, aimed between the
// mouth and the eyes (40% of the way up).
std::vector<importer::Camera> default_helmet_cameras(const importer::BlendshapeRig& rig, const importer::RigDescription& desc);

// The lens `--lens default` gives camera `index` of a width x height helmet camera (footage, the
// calibration sequence): focal length near 850 px at 1920 wide (scaled with the width), the principal
// point a few pixels off centre, Brown-Conrady barrel distortion with k1 near -0.2 (a wide HMC lens: the
// sensor's corners see about 60 degrees off axis), small tangential terms; each camera a little different.
importer::Lens default_hmc_lens(int index, int width, int height);

// `camera` seen through `lens`: its pose kept (decompose_projection when it has none), intrinsics and
// distortion set, projection K [R | t] (the ideal pinhole of the lens; captures stay undistorted).
importer::Camera with_lens(importer::Camera camera, const importer::Lens& lens);

}  // namespace oris::synth
