#include "omnipitch/common/version.hpp"

#include "omnipitch_version.h"  // generated at build time (cmake/WriteVersion.cmake)

namespace omnipitch {

std::string versionText() { return OMNIPITCH_VERSION_TEXT; }

}  // namespace omnipitch
