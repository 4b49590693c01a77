// Compiled (never run) with -fno-exceptions -fno-rtti: the trajectory headers need neither.
#include "ztrack/trajectory/cc_trajectory.hpp"
#include "ztrack/trajectory/trajectory_sample.hpp"

template class ztrack::trajectory::CcTrajectory<double, 8>;
template class ztrack::trajectory::CcTrajectory<float, 8>;
