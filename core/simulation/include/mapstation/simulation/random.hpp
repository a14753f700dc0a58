#pragma once
// A small, fully specified random generator so that simulated sessions are bit-identical for a
// seed on every machine and thread count (std::normal_distribution is implementation-defined).
// xoshiro256** seeded through SplitMix64; Gaussians by the Box-Muller transform.
#include <cstdint>

namespace mapstation::simulation {

// Mixes a user seed with a stream id (what the numbers are for) and an index (e.g. the scan
// number), so every scan and the IMU draw from independent, reproducible streams.
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

class Random {
 public:
  explicit Random(std::uint64_t seed);

  std::uint64_t next();
  // Uniform in (0, 1]: never 0, so log() in the Box-Muller transform stays finite.
  double uniform();
  // Standard normal N(0, 1).
  double gaussian();

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Stream ids for streamSeed.
constexpr std::uint64_t kStreamLidar = 1;
constexpr std::uint64_t kStreamImu = 2;
constexpr std::uint64_t kStreamDrift = 3;  // driftedTrajectory

}  // namespace mapstation::simulation
