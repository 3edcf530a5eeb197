// A scenario's model for provenance: the fingerprint of the compiled MJCF and its files' texts.
#include "planner/sim/model_source.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/mujoco_guard.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::MujocoTest;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A copy of the data directory's PEG scenario and robot under a per-test temp dir: DIR/scenarios/peg
// and DIR/robots, so the scenario's includes (../../robots/...) resolve as in data/.
std::string CopyPeg(const std::string& test) {
  const std::string dir = testing::FreshTempDir("model_source_test", test);
  fs::create_directories(dir + "/scenarios");
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg", dir + "/scenarios/peg", fs::copy_options::recursive);
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/robots", dir + "/robots", fs::copy_options::recursive);
  return dir + "/scenarios/peg";
}

// Replaces the first `from` in `path` by `to`; fails the test if there is none.
void Edit(const fs::path& path, const std::string& from, const std::string& to) {
  std::string text = ReadFile(path);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in " << path;
  text.replace(at, from.size(), to);
  std::ofstream(path) << text;
}

class ModelSourceTest : public MujocoTest {};

TEST_F(ModelSourceTest, SameScenarioSameFingerprint) {
  const Scenario a = LoadScenario("peg"), b = LoadScenario("peg");
  const ModelSource x = ScenarioModelSource(a), y = ScenarioModelSource(b);
  EXPECT_TRUE(x.recorded());
  EXPECT_EQ(x.fingerprint.size(), 16u);
  EXPECT_EQ(x.fingerprint, y.fingerprint);
  EXPECT_EQ(x.mjcf_path, a.config().mjcf_path);
  // The fingerprint is the compiled model's: a copy elsewhere has the same one; another scenario not.
  EXPECT_EQ(ScenarioModelSource(LoadScenario(CopyPeg("copy"))).fingerprint, x.fingerprint);
  EXPECT_NE(ScenarioModelSource(LoadScenario("gear")).fingerprint, x.fingerprint);
  EXPECT_EQ(ModelFingerprint(*LoadMjcfFile(a.config().mjcf_path)), x.fingerprint);
}

TEST_F(ModelSourceTest, FilesAreTheMainMjcfAndEveryIncludeResolvedAgainstItsDirectory) {
  const Scenario s = LoadScenario("peg");
  const ModelSource m = ScenarioModelSource(s);
  ASSERT_EQ(m.files.size(), 4u);
  EXPECT_EQ(m.files[0].path, "peg.xml");
  EXPECT_EQ(m.files[1].path, "../../robots/iiwa7/defaults.xml");
  EXPECT_EQ(m.files[2].path, "../../robots/iiwa7/arm.xml");
  // arm.xml's <include file="payload.xml"/> is the scenario's payload (MuJoCo resolves every include
  // against the main file's directory), not data/robots/iiwa7/payload.xml.
  EXPECT_EQ(m.files[3].path, "payload.xml");
  const fs::path dir = fs::path(s.config().mjcf_path).parent_path();
  for (const MjcfFile& f : m.files) EXPECT_EQ(f.text, ReadFile(dir / f.path)) << f.path;
}

TEST_F(ModelSourceTest, OneNumberChangesTheFingerprintACommentDoesNot) {
  const std::string dir = CopyPeg("edit");
  const ModelSource before = ScenarioModelSource(LoadScenario(dir));
  // A comment changes a file's text, not the compiled model.
  Edit(dir + "/peg.xml", "<!-- Goal:", "<!-- An edited comment. Goal:");
  const ModelSource comment = ScenarioModelSource(LoadScenario(dir));
  EXPECT_EQ(comment.fingerprint, before.fingerprint);
  EXPECT_NE(comment.files[0].text, before.files[0].text);
  // One number of the fixture: a wall 0.05 mm further out.
  Edit(dir + "/peg.xml", "pos=\" 0.02025 0 -0.015\"", "pos=\" 0.0203 0 -0.015\"");
  const ModelSource wall = ScenarioModelSource(LoadScenario(dir));
  EXPECT_NE(wall.fingerprint, before.fingerprint);
  // A number in a file included by an included file (the payload, included by the arm).
  const std::string dir2 = CopyPeg("edit_payload");
  Edit(dir2 + "/payload.xml", "mass=\"0.1\"", "mass=\"0.11\"");
  const ModelSource payload = ScenarioModelSource(LoadScenario(dir2));
  EXPECT_NE(payload.fingerprint, before.fingerprint);
  EXPECT_NE(payload.files[3].text, before.files[3].text);
  EXPECT_EQ(payload.files[0].text, before.files[0].text);
}

TEST_F(ModelSourceTest, IncludesInCommentsAreSkippedAndMissingOnesNamed) {
  const std::string dir = testing::FreshTempDir("model_source_test", "includes");
  std::ofstream(dir + "/main.xml") << "<mujoco>\n  <!-- <include file=\"old.xml\"/> -->\n"
                                   << "  <include file='sub/a.xml' />\n  <worldbody/>\n</mujoco>\n";
  fs::create_directories(dir + "/sub");
  // Resolved against the main file's directory, as MuJoCo does: b.xml next to main.xml, not in sub/.
  std::ofstream(dir + "/sub/a.xml") << "<mujoco><include\n   file=\"b.xml\"/></mujoco>\n";
  std::ofstream(dir + "/b.xml") << "<mujoco><include file=\"sub/a.xml\"/></mujoco>\n";  // a cycle, read once
  const std::vector<MjcfFile> files = ReadMjcfFiles(dir + "/main.xml");
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].path, "main.xml");
  EXPECT_EQ(files[1].path, "sub/a.xml");
  EXPECT_EQ(files[2].path, "b.xml");
  std::ofstream(dir + "/b.xml") << "<mujoco><include file=\"gone.xml\"/></mujoco>\n";
  try {
    ReadMjcfFiles(dir + "/main.xml");
    ADD_FAILURE() << "a missing include was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir + "/b.xml"), std::string::npos) << m;
    EXPECT_NE(m.find("gone.xml"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace rcap
