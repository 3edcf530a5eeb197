#pragma once
// Shards of a run (docs/SCALE.md): shard I of N (1-based, "I/N") does the contiguous index range
// [floor(T (I-1) / N), floor(T I / N)) of T items. Every index belongs to exactly one shard, the
// shards' sizes differ by at most one, and because every random draw is keyed by its index, the
// union of the shards' results is the unsharded run's.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace rcap {

struct Shard {
  std::int64_t index = 1;  ///< 1..count
  std::int64_t count = 1;
  bool whole() const { return count == 1; }
  std::string Name() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
};

/// Parses "I/N" with 1 <= I <= N <= 1e6; throws std::invalid_argument saying what is wrong.
inline Shard ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  auto integer = [&](const std::string& s, const char* what) {
    if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("shard '" + text + "': " + what + " must be a positive integer (I/N, e.g. 2/8)");
    }
    return std::stoll(s);
  };
  if (slash == std::string::npos) throw std::invalid_argument("shard '" + text + "': expected I/N, e.g. 2/8");
  Shard s;
  s.index = integer(text.substr(0, slash), "I");
  s.count = integer(text.substr(slash + 1), "N");
  if (s.count < 1 || s.count > 1000000) throw std::invalid_argument("shard '" + text + "': N must be in [1, 1e6]");
  if (s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("shard '" + text + "': I must be in [1, N] (shards are numbered from 1)");
  }
  return s;
}

/// The index range [begin, end) of shard `s` of `total` items.
inline std::pair<std::int64_t, std::int64_t> ShardRange(std::int64_t total, const Shard& s) {
  // total * index fits in 64 bits for total < 9e12 (N <= 1e6).
  return {total * (s.index - 1) / s.count, total * s.index / s.count};
}

}  // namespace rcap
