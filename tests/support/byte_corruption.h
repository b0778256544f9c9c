// Random corruption of a file's bytes, for reader robustness tests: a reader must reject a damaged file
// with its own error type and nothing else (an escaping exception fails the test; a crash or an
// out-of-bounds read is caught when the tests run under ORIS_SANITIZE=ON).
#pragma once

#include <random>
#include <string>

namespace oris::test {

// Reads `trials` copies of `bytes`, each with 3 random bytes overwritten by random values (a fixed
// `seed`, so every run edits the same bytes), through `read(const std::string&)`. Returns how many
// threw `Error`; edits that keep the file readable decode and count as 0.
template <class Error, class Read>
int count_rejected_random_edits(const std::string& bytes, int trials, unsigned seed, Read&& read) {
  std::mt19937 rng(seed);
  int errors = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::string bad = bytes;
    for (int k = 0; k < 3; ++k) bad[rng() % bad.size()] = static_cast<char>(rng() & 0xFF);
    try {
      read(bad);
    } catch (const Error&) {
      ++errors;
    }
  }
  return errors;
}

}  // namespace oris::test
