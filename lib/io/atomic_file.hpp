// Atomic file output: a reader sees either the old file or the complete new one, never a torn write.
#pragma once

#include <string>

namespace vic {

// Writes `content` to a temporary file beside `path` (same folder, so the rename cannot cross file
// systems), fsyncs it, renames it over `path` and fsyncs the folder. Creates missing parent folders.
// Throws vic::Error(VIC_ERROR_IO, "PATH: reason") on failure, leaving no temporary file behind.
void write_file_atomic(const std::string& path, const std::string& content);

// Creates `path` and its missing parents (no-op if it is a folder already). Throws
// vic::Error(VIC_ERROR_IO, "PATH: reason") on failure or if `path` exists and is not a folder.
void make_directories(const std::string& path);

}  // namespace vic
