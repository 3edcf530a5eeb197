// The provenance record both file kinds share: round trip, older files without a model, bad records.
#include "planner/io/provenance.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/planner/io/sample_provenance.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectSameProvenance;
using testing::SampleProvenance;

std::string Temp(const std::string& name) { return testing::TempPath("provenance_test", name); }

void Write(const std::string& path, const Provenance& p) {
  h5::Node f = h5::CreateFile(path);
  WriteProvenance(f, p);
  f.CloseFile();
}

TEST(ProvenanceTest, RoundTripsEveryFieldAndLongTexts) {
  Provenance p = SampleProvenance();
  // MJCF files longer than an HDF5 attribute may be (64 KiB), with non-ASCII text.
  p.model.files.push_back({"../../robots/big.xml", "<mujoco> <!-- \u00b5m, \u00b0 -->" + std::string(200000, ' ') + "</mujoco>"});
  const std::string path = Temp("round_trip.h5");
  Write(path, p);
  const h5::Node f = h5::OpenFile(path);
  ExpectSameProvenance(ReadProvenance(f, /*with_model=*/true), p);
  // A reader of an older version ignores the model (as those files have none).
  const Provenance old = ReadProvenance(f, /*with_model=*/false);
  EXPECT_FALSE(old.model.recorded());
  EXPECT_TRUE(old.model.files.empty());
  EXPECT_EQ(old.scenario_ini, p.scenario_ini);
  EXPECT_EQ(old.rcap_version, p.rcap_version);
  // The layout docs/FORMATS.md describes.
  EXPECT_EQ(f.StringAttr("model_fingerprint_fnv1a64"), "0123456789abcdef");
  EXPECT_EQ(f.OpenGroup("mjcf").OpenGroup("001").StringAttr("path"), "payload.xml");
  EXPECT_EQ(f.OpenGroup("mjcf").IntAttr("files"), 3);
}

TEST(ProvenanceTest, AModelIsRequiredToWrite) {
  Provenance p = SampleProvenance();
  p.model = ModelSource{};
  h5::Node f = h5::CreateFile(Temp("no_model.h5"));
  EXPECT_THROW(WriteProvenance(f, p), std::logic_error);
}

TEST(ProvenanceTest, DamagedRecordsAreNamed) {
  const std::string path = Temp("damaged.h5");
  Write(path, SampleProvenance());
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("model_fingerprint_fnv1a64", std::string("not-a-hash"));
  }
  try {
    ReadProvenance(h5::OpenFile(path), true);
    ADD_FAILURE() << "a malformed fingerprint was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("'model_fingerprint_fnv1a64' must be 16 hex digits, got 'not-a-hash'"), std::string::npos) << m;
  }
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    H5Adelete(f.id(), "model_fingerprint_fnv1a64");
  }
  try {
    ReadProvenance(h5::OpenFile(path), true);
    ADD_FAILURE() << "a missing fingerprint was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing attribute 'model_fingerprint_fnv1a64'"), std::string::npos) << e.what();
  }
  Write(path, SampleProvenance());
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.OpenGroup("mjcf").SetAttr("files", std::int64_t{3});
  }
  try {
    ReadProvenance(h5::OpenFile(path), true);
    ADD_FAILURE() << "a missing MJCF file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": /mjcf: missing group '002'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rcap
