#include "planner/base/random.h"

#include <cmath>
#include <stdexcept>

#include <Random123/philox.h>

namespace rcap {

std::uint64_t CounterRng::Bits(std::uint64_t index, std::uint64_t slot) const {
  r123::Philox4x64 philox;
  const r123::Philox4x64::key_type key = {{seed_, stream_}};
  const r123::Philox4x64::ctr_type ctr = {{index, slot / 4, 0x72636170u /* "rcap" */, 0}};
  return philox(ctr, key)[slot % 4];
}

double CounterRng::Uniform01(std::uint64_t index, std::uint64_t slot) const {
  // 53 random mantissa bits, offset by half a unit: never exactly 0 or 1.
  return (static_cast<double>(Bits(index, slot) >> 11) + 0.5) * 0x1.0p-53;
}

double CounterRng::Uniform(std::uint64_t index, std::uint64_t slot, double lo, double hi) const {
  return lo + (hi - lo) * Uniform01(index, slot);
}

double CounterRng::LogUniform(std::uint64_t index, std::uint64_t slot, double lo, double hi) const {
  if (!(lo > 0.0) || !(hi >= lo)) throw std::invalid_argument("LogUniform needs 0 < lo <= hi");
  return std::exp2(Uniform(index, slot, std::log2(lo), std::log2(hi)));
}

std::uint64_t RandomStream::Index(std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("RandomStream::Index(0)");
  const auto i = static_cast<std::uint64_t>(Uniform01() * static_cast<double>(n));
  return i < n ? i : n - 1;
}

}  // namespace rcap
