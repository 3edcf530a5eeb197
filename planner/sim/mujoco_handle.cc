#include "planner/sim/mujoco_handle.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>
#include <stdexcept>

namespace rcap {

void CheckMujocoVersion() {
  const int v = mj_version();
  if (v / 10 != kRequiredMujocoVersion / 10) {
    throw std::runtime_error("rcap needs MuJoCo 2.2.x (measured on 2.2.2), but the library is " +
                             std::string(mj_versionString()));
  }
}

namespace {
constexpr int kErrorSize = 1000;

UniqueMjModel LoadWithVfs(const std::string& path, const mjVFS* vfs, const std::string& label) {
  CheckMujocoVersion();
  char error[kErrorSize] = "";
  mjModel* m = mj_loadXML(path.c_str(), vfs, error, kErrorSize);
  if (!m) {
    throw std::runtime_error(label + ": MuJoCo could not load the model: " +
                             (error[0] ? std::string(error) : std::string("unknown error")));
  }
  return UniqueMjModel(m);
}

// MuJoCo's own handlers print to stdout, append to MUJOCO_LOG.TXT in the working directory and, on an
// error, wait for Enter. rcap's: one line on stderr per distinct warning (the simulation also counts
// warnings in mjData, which the planner and evaluator check), and an error ends the run with exit
// code 1 (MuJoCo cannot continue after one; outputs are written to .tmp files, so none is partial).
void WarningToStderr(const char* msg) {
  static std::mutex mutex;
  static std::set<std::string> seen;
  const std::lock_guard<std::mutex> lock(mutex);
  // One line per kind: messages differ in their time stamps ("... Time = 1.2350."), so the kind is the
  // message's first 40 characters.
  if (seen.size() < 32 && seen.insert(std::string(msg).substr(0, 40)).second) {
    std::fprintf(stderr, "rcap: MuJoCo warning (shown once per kind; outcomes record it): %s\n", msg);
  }
}

[[noreturn]] void ErrorToExit(const char* msg) {
  std::fprintf(stderr, "rcap: error: MuJoCo: %s\n", msg);
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(1);
}
}  // namespace

UniqueMjModel LoadMjcfFile(const std::string& path) {
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw std::runtime_error(path + ": cannot open MJCF file");
  }
  return LoadWithVfs(path, nullptr, path);
}

UniqueMjModel LoadMjcfString(const std::string& xml, const std::string& name) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, name.c_str(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw std::runtime_error(name + ": could not create an in-memory MJCF file");
  }
  const int i = mj_findFileVFS(&vfs, name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[i]));
  try {
    UniqueMjModel m = LoadWithVfs(name, &vfs, name);
    mj_deleteVFS(&vfs);
    return m;
  } catch (...) {
    mj_deleteVFS(&vfs);
    throw;
  }
}

UniqueMjModel CopyModel(const mjModel& m) {
  mjModel* c = mj_copyModel(nullptr, &m);
  if (!c) throw std::runtime_error("mj_copyModel failed");
  return UniqueMjModel(c);
}

UniqueMjData MakeData(const mjModel& m) {
  mjData* d = mj_makeData(&m);
  if (!d) throw std::runtime_error("mj_makeData failed");
  return UniqueMjData(d);
}

void InstallMujocoHandlers() {
  mju_user_warning = WarningToStderr;
  mju_user_error = ErrorToExit;
}

int RequireId(const mjModel& m, mjtObj type, const std::string& name, const std::string& what) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw std::runtime_error(what + " '" + name + "' not found in the model");
  return id;
}

}  // namespace rcap
