#include "wind/wind_field.h"
