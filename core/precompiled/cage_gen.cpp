// The cage generator, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_GENERATE_CAGE

#include "cagelab/cage_gen/generate_cage.h"
