// The fit's model of a beam experiment.
#include "fit_model_impl.h"
#include "flexid/ancf/cantilever_model.h"

namespace flexid::identify::detail {
FLEXID_IDENTIFY_INSTANTIATE_FIT_MODEL(ancf::CantileverModel)
}  // namespace flexid::identify::detail
