#pragma once
// A provenance record for the formats' tests, and a field-by-field comparison.
#include <gtest/gtest.h>

#include "planner/io/provenance.h"

namespace rcap::testing {

inline Provenance SampleProvenance() {
  Provenance p;
  p.scenario = "peg";
  p.scenario_ini = "[scenario]\nname = peg\nmjcf = peg.xml\n";
  p.model.fingerprint = "0123456789abcdef";
  p.model.mjcf_path = "/data/scenarios/peg/peg.xml";
  p.model.files = {{"peg.xml", "<mujoco>\n  <include file=\"payload.xml\"/>\n</mujoco>\n"},
                   {"payload.xml", "<mujoco><body name=\"peg\" pos=\"0 0 0.04\"/></mujoco>\n"}};
  p.command_line = "rcap-plan --method mbest";
  p.rcap_version = "0.1.0 (test)";
  p.mujoco_version = "2.2.2";
  return p;
}

inline void ExpectSameProvenance(const Provenance& a, const Provenance& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.scenario_ini, b.scenario_ini);
  EXPECT_EQ(a.model.fingerprint, b.model.fingerprint);
  EXPECT_EQ(a.model.mjcf_path, b.model.mjcf_path);
  ASSERT_EQ(a.model.files.size(), b.model.files.size());
  for (std::size_t i = 0; i < a.model.files.size(); ++i) {
    EXPECT_EQ(a.model.files[i].path, b.model.files[i].path) << i;
    EXPECT_EQ(a.model.files[i].text, b.model.files[i].text) << i;
  }
  EXPECT_EQ(a.command_line, b.command_line);
  EXPECT_EQ(a.rcap_version, b.rcap_version);
  EXPECT_EQ(a.mujoco_version, b.mujoco_version);
}

}  // namespace rcap::testing
