#include "addedmass/core/version.hpp"

namespace addedmass::core {

const char* project_version() { return ADDEDMASS_VERSION; }

}  // namespace addedmass::core
