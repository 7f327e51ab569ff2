#include "control/delta_kinematics.h"
// implementation in progress
