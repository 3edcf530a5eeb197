#pragma once
// RAII ownership of MuJoCo models and data, model loading with clear errors, and the version pin.

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace rcap {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using UniqueMjModel = std::unique_ptr<mjModel, MjModelDeleter>;
using UniqueMjData = std::unique_ptr<mjData, MjDataDeleter>;

/// The MuJoCo version rcap was measured with (2.2.2 -> 222).
inline constexpr int kRequiredMujocoVersion = 222;

/// Throws std::runtime_error unless the linked MuJoCo library is 2.2.x.
void CheckMujocoVersion();

/// Loads an MJCF file. Throws std::runtime_error naming the file and MuJoCo's message.
UniqueMjModel LoadMjcfFile(const std::string& path);

/// Loads an MJCF document held in memory (tests, generated models). `name` is used in messages.
UniqueMjModel LoadMjcfString(const std::string& xml, const std::string& name = "inline.xml");

/// A fresh copy of `m` (mj_copyModel); every worker writes per-particle parameters into its own.
UniqueMjModel CopyModel(const mjModel& m);

UniqueMjData MakeData(const mjModel& m);

/// Replaces MuJoCo's handlers (stdout, MUJOCO_LOG.TXT, "Press Enter to exit"): a warning becomes one
/// line on stderr per kind (rcap reads the per-mjData warning counters for its verdicts, and one
/// unstable particle among thousands of replays must not flood stderr); an error ends the process with
/// an rcap message on stderr and exit code 1. Called by the executables; tests install their own
/// warning handler that fails the test (tests/support/mujoco_guard.h).
void InstallMujocoHandlers();

/// Id of a named object, or throws std::runtime_error("<what> '<name>' not found").
int RequireId(const mjModel& m, mjtObj type, const std::string& name, const std::string& what);

}  // namespace rcap
