// The fit's model of a plate experiment.
#include "fit_model_impl.h"
#include "flexid/ancf/plate_model.h"

namespace flexid::identify::detail {
FLEXID_IDENTIFY_INSTANTIATE_FIT_MODEL(ancf::PlateModel)
}  // namespace flexid::identify::detail
