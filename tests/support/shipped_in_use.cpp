// The scenarios of these tests run as under the kbc program: plant type 'mujoco' where kbc was built with
// MuJoCo (tools/kbc/use_shipped.hpp).
#include "use_shipped.hpp"

static const bool shipped_in_use = (kbc::use_shipped_plants(), true);
