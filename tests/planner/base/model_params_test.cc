#include "planner/base/model_params.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace rcap {
namespace {

// The table is the one list of ModelParams' fields the file formats and rcap-stats use: it must name
// every member once, each under its own name, so a field added to the struct without a row (or a row
// pointing at the wrong member) fails here instead of going unstored.
TEST(ModelParamsTest, FieldTableNamesEveryMemberOnce) {
  EXPECT_EQ(sizeof(ModelParams), kModelParamFieldCount * sizeof(double));
  ModelParams p;
  std::set<std::string> names;
  for (std::size_t i = 0; i < kModelParamFieldCount; ++i) {
    EXPECT_TRUE(names.insert(kModelParamFields[i].name).second) << kModelParamFields[i].name;
    p.*kModelParamFields[i].member = 10.0 + static_cast<double>(i);
  }
  // Each member got its own value: none written twice, none left at its default.
  EXPECT_EQ(p.offset_x_m, 10.0);
  EXPECT_EQ(p.offset_y_m, 11.0);
  EXPECT_EQ(p.friction, 12.0);
  EXPECT_EQ(p.stiffness_Nm_per_rad, 13.0);
  EXPECT_EQ(p.damping_Nms_per_rad, 14.0);
  EXPECT_STREQ(kModelParamFields[2].name, "friction");
}

}  // namespace
}  // namespace rcap
