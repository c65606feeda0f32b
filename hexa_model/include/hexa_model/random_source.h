// A seeded source of uniform and normal numbers that gives the same sequence on every platform
// and standard library (std::normal_distribution is implementation-defined): xoshiro256**
// seeded through splitmix64, and the Box-Muller transform. Used by the wind and sensor models.
#pragma once

#include <cstdint>

namespace hexa_model {

class RandomSource {
 public:
  explicit RandomSource(std::uint64_t seed);
  std::uint64_t next();  // 64 uniform bits
  double uniform();      // in (0, 1), 53 bits
  double normal();       // N(0, 1)

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hexa_model
