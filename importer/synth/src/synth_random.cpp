#include "oris/synth/synth_random.h"

#include <cmath>
#include <numbers>

namespace oris::synth {

namespace {

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

SynthRandom SynthRandom::for_stream(std::uint64_t seed, int frame_index, int camera_index, RandomStream stream) {
  std::uint64_t h = mix(seed + 0x9e3779b97f4a7c15ULL);
  h = mix(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(frame_index)) + 0x632be59bd9b4e019ULL));
  h = mix(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(camera_index)) + 0x8cb92ba72f3d8dd7ULL));
  h = mix(h ^ (static_cast<std::uint64_t>(stream) * 0xd6e8feb86659fd93ULL));
  return SynthRandom(h);
}

std::uint64_t SynthRandom::next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  return mix(state_);
}

double SynthRandom::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double SynthRandom::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace oris::synth
