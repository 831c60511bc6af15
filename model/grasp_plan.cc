#include "model/grasp_plan.h"
