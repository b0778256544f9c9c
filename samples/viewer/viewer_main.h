// The part of main() both oris-viewer builds share: exit statuses (0 done, 1 bad input naming the file,
// 2 bad usage) and the one-line error message.
#pragma once

#include <cstdio>
#include <exception>

#include "arg_parser.h"

namespace oris::viewer {

template <class Body>
int run_main(Body&& body) {
  try {
    return body();
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oris-viewer: %s\n", e.what());
    return 1;
  }
}

}  // namespace oris::viewer
