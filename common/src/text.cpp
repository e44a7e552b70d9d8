#include "omnipitch/common/text.hpp"

#include <cstdarg>
#include <cstdio>
#include <vector>

namespace omnipitch {

std::string printed(const char* format, ...) {
  std::va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string text;
  if (n > 0) {
    std::vector<char> buffer(static_cast<std::size_t>(n) + 1);
    std::vsnprintf(buffer.data(), buffer.size(), format, again);
    text.assign(buffer.data(), static_cast<std::size_t>(n));
  }
  va_end(again);
  return text;
}

}  // namespace omnipitch
