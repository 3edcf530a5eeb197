#pragma once
#include <string>

namespace rcap {

/// An output that is written to PATH.tmp and renamed to PATH only when complete, so a failed or
/// interrupted run never leaves a partial file under the final name (docs/RELIABILITY.md). The one
/// place that knows the .tmp convention: WriteFileAtomically and the HDF5 writers (plans, outcomes)
/// all go through it.
class AtomicOutput {
 public:
  /// Creates PATH's parent directories (missing ones; throws naming PATH when it cannot).
  explicit AtomicOutput(std::string path);
  const std::string& path() const { return path_; }
  const std::string& tmp() const { return tmp_; }
  bool TmpExists() const;
  /// Renames PATH.tmp to PATH, replacing what was there. On failure PATH.tmp is removed and this throws
  /// naming both paths and the system's reason.
  void Commit() const;
  /// Removes PATH.tmp if it is there; never throws (for clean-up on an error path).
  void Discard() const noexcept;

 private:
  std::string path_;
  std::string tmp_;
};

/// Writes `content` to `path` atomically (an AtomicOutput). Throws std::runtime_error naming the file.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace rcap
