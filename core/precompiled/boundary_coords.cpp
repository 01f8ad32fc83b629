// The coordinates evaluated in closed form over the cage's faces, compiled once for the precompiled core
// (cagelab/precompiled.h).
#define CAGELAB_COMPILE_MEAN_VALUE
#define CAGELAB_COMPILE_GREEN
#define CAGELAB_COMPILE_QUAD_MEAN_VALUE

#include "cagelab/coords/mean_value.h"
#include "cagelab/coords/green.h"
#include "cagelab/coords/quad_mean_value.h"
