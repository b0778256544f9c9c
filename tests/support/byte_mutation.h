// Deterministic mutations of seed files for the fuzz-body replays in the unit tests: 1 to 4 edits of a
// random seed, each an overwritten, inserted or erased byte run, a truncation or a splice with another
// seed (a fixed generator, so every run tries the same inputs).
#pragma once

#include <algorithm>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace oris::test {

inline std::string mutated_seed(const std::vector<std::string>& seeds, std::mt19937& rng) {
  std::string bytes = seeds[rng() % seeds.size()];
  const int edits = 1 + int(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const size_t at = bytes.empty() ? 0 : rng() % bytes.size();
    switch (rng() % 5) {
      case 0:
        if (!bytes.empty()) bytes[at] = char(rng() & 0xFF);
        break;
      case 1: bytes.insert(bytes.begin() + std::ptrdiff_t(at), char(rng() & 0xFF)); break;
      case 2:
        if (!bytes.empty()) bytes.erase(at, 1 + rng() % 8);
        break;
      case 3: bytes.resize(at); break;
      default: {
        const std::string& other = seeds[rng() % seeds.size()];
        bytes = bytes.substr(0, at) + other.substr(std::min(other.size(), at));
        break;
      }
    }
  }
  return bytes;
}

}  // namespace oris::test
