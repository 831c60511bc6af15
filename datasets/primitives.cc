#include "datasets/primitives.h"
