#pragma once
// The benches' command line: an optional scene, then optional counts, each a whole number
// >= 1; -h or --help prints the usage. A bad argument is one clear error and exit code 2.

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace omnipitch::bench {

struct Args {
  std::string scene;
  std::vector<int> counts;  // in the order of `counts` given to parseArgs
};

/// `counts`: each count's name and default. Exits on --help (0) and on a bad argument (2).
inline Args parseArgs(int argc, char** argv, const char* usage, std::string default_scene,
                      const std::vector<std::pair<const char*, int>>& counts) {
  const char* name = argc > 0 ? argv[0] : "bench";
  if (const char* slash = std::strrchr(name, '/')) name = slash + 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::printf("%s", usage);
      std::exit(0);
    }
  }
  if (argc - 2 > static_cast<int>(counts.size())) {
    std::fprintf(stderr, "%s: %d arguments: expected at most %zu (see --help)\n", name, argc - 1,
                 counts.size() + 1);
    std::exit(2);
  }
  Args out{argc > 1 ? argv[1] : std::move(default_scene), {}};
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const int i = static_cast<int>(k) + 2;
    if (i >= argc) {
      out.counts.push_back(counts[k].second);
      continue;
    }
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(argv[i], &end, 10);
    if (end == argv[i] || *end != '\0' || errno != 0 || v < 1 || v > 100000000) {
      std::fprintf(stderr, "%s: %s '%s': expected a whole number >= 1 (see --help)\n", name,
                   counts[k].first, argv[i]);
      std::exit(2);
    }
    out.counts.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace omnipitch::bench
