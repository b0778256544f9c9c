// RenderError: the headless renderer could not do what was asked (no OSMesa context, a GL error, a
// size the rasterizer cannot hold). The message says which step failed and why.
#pragma once

#include <stdexcept>
#include <string>

namespace oris::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace oris::render
