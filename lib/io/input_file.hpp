// Reading an input file whole. A file that cannot be read is bad input (the user named it or the
// dataset layout requires it), so the failure is vic::Error(VIC_ERROR_BAD_INPUT, "PATH: reason").
#pragma once

#include <string>

namespace vic {

// The file's bytes, read with one read call for a regular file.
std::string read_input_file(const std::string& path);

}  // namespace vic
