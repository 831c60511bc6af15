#include "model/mesh.h"
