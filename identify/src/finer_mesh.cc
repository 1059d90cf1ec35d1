#include "flexid/identify/finer_mesh.h"

#include <cmath>

namespace flexid::identify {

namespace {
std::string count(int elements, double ratio) {
  return std::to_string(static_cast<int>(std::ceil(elements * std::sqrt(ratio))));
}
}  // namespace

std::string finer_mesh(const ancf::CantileverSpec& s, double ratio) { return count(s.elements, ratio) + " elements"; }

std::string finer_mesh(const ancf::PlateSpec& s, double ratio) {
  return count(s.elements_x, ratio) + " x " + count(s.elements_y, ratio) + " elements";
}

}  // namespace flexid::identify
