#include <iostream>
#include <string>
#include <vector>

#include "omnipitch/cli/cli.hpp"

int main(int argc, char** argv) {
  return omnipitch::runCli(std::vector<std::string>(argv + 1, argv + argc), std::cin, std::cout,
                           std::cerr);
}
