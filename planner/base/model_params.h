#pragma once
// One particle's (or one execution's) model parameters theta: plain data, shared by the simulation,
// the file formats and the statistics.

#include <cstddef>

namespace rcap {

struct ModelParams {
  double offset_x_m = 0.0;
  double offset_y_m = 0.0;
  double friction = 1.0;
  double stiffness_Nm_per_rad = 0.0;  ///< ignored for rigid parts
  double damping_Nms_per_rad = 0.0;   ///< ignored for rigid parts
};

// Every field of ModelParams with the name it is stored under, in file order: the plans file's
// particle columns, the outcomes file's parameter columns and `rcap-stats difference --paired`'s
// comparison of draws all take it from here (a field added above belongs here too; a test checks
// the table covers the struct).
struct ModelParamField {
  const char* name;
  double ModelParams::*member;
};
inline constexpr ModelParamField kModelParamFields[] = {
    {"offset_x_m", &ModelParams::offset_x_m},
    {"offset_y_m", &ModelParams::offset_y_m},
    {"friction", &ModelParams::friction},
    {"stiffness_Nm_per_rad", &ModelParams::stiffness_Nm_per_rad},
    {"damping_Nms_per_rad", &ModelParams::damping_Nms_per_rad},
};
inline constexpr std::size_t kModelParamFieldCount = sizeof(kModelParamFields) / sizeof(kModelParamFields[0]);

}  // namespace rcap
