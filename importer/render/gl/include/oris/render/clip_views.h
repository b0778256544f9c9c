// Named views of a clip node for renders (`oris render --camera`, the golden render tests): cameras
// framing the node's neutral mesh, fixed for the whole clip so only the animation changes a picture.
//
// Rig space as the procedural rig, ICT-FaceKit and their creatures have it: +Y up, +Z forward (out of
// the face), +X the actor's left. The face is the vertices some target moves (the whole mesh when none
// does); the mouth, the vertices the "jaw*" and "mouth*" targets move by more than a third of their
// largest delta (the face when the node has no such target).
#pragma once

#include <string>
#include <vector>

#include "oris/render/camera.h"
#include "oris/runtime/clip.h"

namespace oris::render {

// "front", "left" (the camera on the actor's left), "right", "three-quarter" (front and left), "mouth".
const std::vector<std::string>& clip_view_names();

// The view's camera, width x height pixels, looking at the node's neutral (metres). Throws
// std::invalid_argument naming the view when it is not one of clip_view_names().
PinholeCamera clip_view_camera(const runtime::ClipNode& node, const std::string& view, int width, int height);

}  // namespace oris::render
