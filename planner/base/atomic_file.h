#pragma once
#include <string>

namespace rcap {

/// Writes `content` to `path` atomically: to `path.tmp` first, renamed on success, so a failed or
/// interrupted run never leaves a partial file under the final name. Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace rcap
