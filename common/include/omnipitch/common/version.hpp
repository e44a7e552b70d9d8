#pragma once

#include <string>

namespace omnipitch {

/// The program's version and the commit it was built from: "0.1.0 (git 0123456789ab)",
/// with "-dirty" after the commit when the build's tracked files differed from it. A
/// sweep records it, and sweep-merge refuses shards built from different versions.
std::string versionText();

}  // namespace omnipitch
