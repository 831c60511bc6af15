#include "datasets/mesh_io.h"
