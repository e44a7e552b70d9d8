#pragma once

#include <string>

namespace omnipitch {

/// Writes `content` to `path` whole or not at all: the bytes go to a temporary file in the
/// same folder, which is renamed over `path` only once it is complete. Throws
/// std::runtime_error naming the path when any step fails; `path` is then untouched.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace omnipitch
