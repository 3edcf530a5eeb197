#include "planner/base/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace rcap {

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  const std::filesystem::path p(path_);
  if (!p.has_parent_path()) return;
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error(path_ + ": cannot create directory " + p.parent_path().string() + ": " + ec.message());
}

bool AtomicOutput::TmpExists() const {
  std::error_code ec;
  return std::filesystem::exists(tmp_, ec);
}

void AtomicOutput::Commit() const {
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    Discard();
    throw std::runtime_error(path_ + ": cannot rename " + tmp_ + " to it: " + reason);
  }
}

void AtomicOutput::Discard() const noexcept { std::remove(tmp_.c_str()); }

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const AtomicOutput output(path);
  {
    std::ofstream out(output.tmp(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(output.tmp() + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) {
      output.Discard();
      throw std::runtime_error(output.tmp() + ": write failed");
    }
  }
  output.Commit();
}

}  // namespace rcap
