// Counter-based random numbers: value i of stream (seed, episode, stream) is a
// pure function of those four integers (splitmix64 finaliser chain), so an
// episode is the same on every machine and in every batch position.
#pragma once

#include <cstdint>

namespace uj {

inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  Rng(uint64_t seed, uint64_t episode, uint64_t stream)
      : key_(mix64(mix64(mix64(seed) ^ episode) ^ (stream * 0xd1b54a32d192ed03ull))) {}
  uint64_t next_u64() { return mix64(key_ ^ mix64(ctr_++)); }
  // uniform in [0, 1) with 24 bits
  float uniform() { return static_cast<float>(next_u64() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // uniform integer in [lo, hi]
  int integer(int lo, int hi) {
    return lo + static_cast<int>(next_u64() % static_cast<uint64_t>(hi - lo + 1));
  }
  uint64_t counter() const { return ctr_; }

 private:
  uint64_t key_;
  uint64_t ctr_ = 0;
};

// Stream identifiers (never reorder: they define the episodes).
enum Stream : uint64_t {
  kStreamNodes = 1,
  kStreamStartGoal = 2,
  kStreamOthers = 3,
  kStreamJammer = 4,
  kStreamOtherGoals = 5,
  kStreamJammerAgent = 6,  // the UAV jammer agent's start and goal
  kStreamVirtualJammer = 7,  // an intermittent virtual jammer's on-time, phase and power
};

}  // namespace uj
