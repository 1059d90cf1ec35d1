// The mesh a discretisation warning suggests.
#pragma once

#include <string>

#include "flexid/ancf/cantilever.h"
#include "flexid/ancf/plate.h"

namespace flexid::identify {

/// The mesh whose discretisation error would be about `ratio` (>= 1) times smaller than that of
/// `s`'s mesh, for an error falling as the element size squared: each element count times
/// sqrt(ratio), rounded up; "N elements" for a beam, "NX x NY elements" for a plate.
std::string finer_mesh(const ancf::CantileverSpec& s, double ratio);
std::string finer_mesh(const ancf::PlateSpec& s, double ratio);

}  // namespace flexid::identify
