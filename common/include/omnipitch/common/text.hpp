#pragma once
// printf-style text for the libraries that do not depend on fmt (the core installs without
// it: tests/install/); the CLI, the renderer and the harness use fmt.

#include <string>

namespace omnipitch {

/// `format` with `...` as std::snprintf writes it, whole however long.
std::string printed(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace omnipitch
