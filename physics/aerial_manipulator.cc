#include "physics/aerial_manipulator.h"
// implementation in progress
