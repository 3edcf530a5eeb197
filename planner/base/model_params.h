#pragma once
// One particle's (or one execution's) model parameters theta: plain data, shared by the simulation,
// the file formats and the statistics.

namespace rcap {

struct ModelParams {
  double offset_x_m = 0.0;
  double offset_y_m = 0.0;
  double friction = 1.0;
  double stiffness_Nm_per_rad = 0.0;  ///< ignored for rigid parts
  double damping_Nms_per_rad = 0.0;   ///< ignored for rigid parts
};

}  // namespace rcap
