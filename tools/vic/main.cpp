#include <CLI/CLI.hpp>
#include "vic/vic.h"
int main(int argc, char** argv) {
  CLI::App app{"vic"};
  CLI11_PARSE(app, argc, argv);
  return 0;
}
