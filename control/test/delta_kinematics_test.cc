#include "control/delta_kinematics.h"

#include <gtest/gtest.h>
