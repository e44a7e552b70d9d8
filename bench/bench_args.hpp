#pragma once
// The benches' command line: an optional scene (default scenes/standard.json), then
// optional counts, each a whole number >= 1; -h or --help prints the usage. A bad argument
// is one clear error and exit code 2.

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#ifndef OMNIPITCH_SOURCE_DIR
#error "a bench is compiled with OMNIPITCH_SOURCE_DIR (bench/CMakeLists.txt)"
#endif

namespace omnipitch::bench {

struct Args {
  std::string scene;
  std::vector<int> counts;  // in the order of `counts` given to parseArgs
};

/// `about`: what the bench prints; `counts`: each count's name and default. The usage line
/// is made from the program's name and the counts. Exits on --help (0) and on a bad
/// argument (2).
inline Args parseArgs(int argc, char** argv, const char* about,
                      const std::vector<std::pair<const char*, int>>& counts) {
  const char* name = argc > 0 ? argv[0] : "bench";
  if (const char* slash = std::strrchr(name, '/')) name = slash + 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      std::string names, defaults;
      for (const auto& [count, value] : counts) {
        names += std::string(" [") + count + "]";
        defaults += std::string(", ") + count + " " + std::to_string(value);
      }
      std::printf("usage: %s [SCENE.json]%s\n    (default scenes/standard.json%s)\n%s", name,
                  names.c_str(), defaults.c_str(), about);
      std::exit(0);
    }
  }
  if (argc - 2 > static_cast<int>(counts.size())) {
    std::fprintf(stderr, "%s: %d arguments: expected at most %zu (see --help)\n", name, argc - 1,
                 counts.size() + 1);
    std::exit(2);
  }
  Args out{argc > 1 ? argv[1] : OMNIPITCH_SOURCE_DIR "/scenes/standard.json", {}};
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
