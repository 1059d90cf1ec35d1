// For ancf's .cc files that hold explicit instantiations: the complete Jet type (Ceres's header-only
// jet.h) behind the list of scalars in scalar_types.h.
#pragma once

#include <ceres/jet.h>

#include "flexid/ancf/scalar_types.h"
