// The file readers and writers and the cage checks, compiled once for the precompiled core (cagelab/precompiled.h).
#define CAGELAB_COMPILE_READ_OBJ
#define CAGELAB_COMPILE_READ_OFF
#define CAGELAB_COMPILE_READ_PLY
#define CAGELAB_COMPILE_READ_MESH
#define CAGELAB_COMPILE_WEIGHTS_IO
#define CAGELAB_COMPILE_ANIMATION_IO
#define CAGELAB_COMPILE_WRITE_MESH
#define CAGELAB_COMPILE_ATOMIC_WRITE
#define CAGELAB_COMPILE_CAGE_CHECK

#include "cagelab/io/read_obj.h"
#include "cagelab/io/read_off.h"
#include "cagelab/io/read_ply.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/weights_io.h"
#include "cagelab/animation_io.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/io/atomic_write.h"
#include "cagelab/cage_check.h"
