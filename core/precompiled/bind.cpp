// bind() and the streaming binds, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_BIND
#define CAGELAB_COMPILE_STREAM_BIND

#include "cagelab/bind.h"
#include "cagelab/stream_bind.h"
