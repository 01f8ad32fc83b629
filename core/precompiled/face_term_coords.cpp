// Triquad Green and Somigliana coordinates, and the deformation coefficients of every type (which use
// them), compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_TRIQUAD_GREEN
#define CAGELAB_COMPILE_SOMIGLIANA
#define CAGELAB_COMPILE_BINDING_LAYOUT

#include "cagelab/coords/triquad_green.h"
#include "cagelab/coords/somigliana.h"
#include "cagelab/binding_layout.h"
