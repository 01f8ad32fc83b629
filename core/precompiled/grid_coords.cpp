// The coordinates solved on a grid, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_HARMONIC
#define CAGELAB_COMPILE_BOUNDED_BIHARMONIC
#define CAGELAB_COMPILE_LOCAL_BARYCENTRIC

#include "cagelab/coords/harmonic.h"
#include "cagelab/coords/bounded_biharmonic.h"
#include "cagelab/coords/local_barycentric.h"
