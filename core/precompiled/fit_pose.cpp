// The cage pose fitted to pinned character points, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_FIT_POSE

#include "cagelab/fit_pose.h"
