// SynthRandom: the synthetic capture's random numbers, portable and counter-based, so the same seed
// gives byte-identical files on any standard library and for any number of threads.
//
// Each (seed, frame, camera, stream) gets its own generator: splitmix64 over a hash of the four, then
// uniform doubles from the top 53 bits and normals by Box-Muller. std::normal_distribution is not used
// (its algorithm differs between standard libraries).
#pragma once

#include <cstdint>

namespace oris::synth {

// What a generator is used for: separate streams never share numbers.
enum class RandomStream : std::uint64_t {
  marker_noise = 1,
  marker_dropout = 2,
  curve_noise = 3,
  board_pose = 4,    // the calibration sequence's board poses (frame: the pose)
  sensor_noise = 5,  // read and shot noise of a calibration image (frame: the pose, camera)
  footage_paint = 6, // the extra stipple dots and smudges (frame 0, camera 0)
  footage_noise = 7, // read and shot noise of a footage frame (frame index, camera)
};

class SynthRandom {
 public:
  explicit SynthRandom(std::uint64_t state) : state_(state) {}
  // The generator of `stream` for one frame (its index in the capture) and one camera (its index).
  static SynthRandom for_stream(std::uint64_t seed, int frame_index, int camera_index, RandomStream stream);

  std::uint64_t next();  // splitmix64
  double uniform();      // [0, 1), 53 bits
  double normal();       // standard normal (Box-Muller, one value per call)

 private:
  std::uint64_t state_;
};

}  // namespace oris::synth
