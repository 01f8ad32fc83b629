// The coordinates solved point by point, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_MAX_ENTROPY
#define CAGELAB_COMPILE_MAX_LIKELIHOOD

#include "cagelab/coords/max_entropy.h"
#include "cagelab/coords/max_likelihood.h"
