#include <cstdio>
#include <cstring>

#include "commands.h"

namespace oris::cli {

int not_built(int argc, char** argv, const char* command, const char* usage, const char* issue) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf("usage: %s\n\nNot built yet: %s builds it.\n", usage, issue);
      return 0;
    }
  }
  std::fprintf(stderr, "%s: not built yet (%s builds it)\n", command, issue);
  return 2;
}

}  // namespace oris::cli
