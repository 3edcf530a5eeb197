#pragma once
// Fingerprints of inputs, for provenance.

#include <cstdint>
#include <string>

namespace rcap {

/// FNV-1a 64-bit hash of bytes.
std::uint64_t Fnv1a64(const void* data, std::size_t size, std::uint64_t h = 0xcbf29ce484222325ULL);

/// A hash as 16 hex digits.
std::string HexDigest(std::uint64_t h);

/// FNV-1a 64-bit hash of a file's bytes, as 16 hex digits. Throws naming the file if it cannot be read.
std::string FileHash(const std::string& path);

}  // namespace rcap
