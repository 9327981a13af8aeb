// Output paths are checked before any work, so that bad ones are one clear error (exit 2) and
// nothing is computed for a file that cannot be written.
#pragma once

#include <string>

namespace omnitraj::cli {

// Throws InputError(path, option, ...) when `path` is empty, names a directory, lies in a
// directory that does not exist, or cannot be written for want of permission. A write that
// fails later (a full disk) is write_file_atomically's error (io/json_file.hpp).
void check_output_path(const std::string& path, const char* option = "-o/--output");

}  // namespace omnitraj::cli
