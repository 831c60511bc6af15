#include "model/sha256.h"
