// Output files that are either complete or absent: never half-written.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace cornering {

/// An output that could not be written; what() names the file and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `text` to `path`: into a temporary file in the same folder, renamed
/// over `path` only when complete, so a reader never sees a partial file. "-" writes to standard output. Throws OutputError.
void write_output(const std::string& path, std::string_view text);

/// Checks early that `path` can be written (its folder exists and is
/// writable), so a long computation does not end in an I/O error. Throws
/// OutputError. "-" always passes.
void check_output_path(const std::string& path);

}  // namespace cornering
