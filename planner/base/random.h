#pragma once
// Counter-based random numbers (Random123 Philox4x64): every draw is a pure function of
// (seed, stream, index), so results never depend on thread count, scheduling or sharding.

#include <cstdint>

namespace rcap {

/// A stateless key: draws are addressed by (index, slot) within the (seed, stream) key.
class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {}

  /// Raw 64 random bits for draw `index`, component `slot` (any 64-bit values).
  std::uint64_t Bits(std::uint64_t index, std::uint64_t slot) const;

  /// Uniform on the open interval (0, 1).
  double Uniform01(std::uint64_t index, std::uint64_t slot) const;

  /// Uniform on [lo, hi] (lo == hi returns lo).
  double Uniform(std::uint64_t index, std::uint64_t slot, double lo, double hi) const;

  /// Log-uniform, base 2, on [lo, hi] with 0 < lo <= hi: log2(x) is uniform on [log2 lo, log2 hi].
  double LogUniform(std::uint64_t index, std::uint64_t slot, double lo, double hi) const;

  std::uint64_t seed() const { return seed_; }
  std::uint64_t stream() const { return stream_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
};

/// A sequential view of one counter stream, for iterative algorithms (the planner's sampler).
/// Its state is just the next index: copying it forks the sequence deterministically.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t stream) : rng_(seed, stream) {}
  double Uniform01() { return rng_.Uniform01(next_++, 0); }
  double Uniform(double lo, double hi) { return rng_.Uniform(next_++, 0, lo, hi); }
  /// 64 raw bits (e.g. the key of a keyed sub-stream).
  std::uint64_t Bits() { return rng_.Bits(next_++, 0); }
  /// Uniform integer in [0, n), n > 0.
  std::uint64_t Index(std::uint64_t n);
  std::uint64_t draws() const { return next_; }

 private:
  CounterRng rng_;
  std::uint64_t next_ = 0;
};

}  // namespace rcap
