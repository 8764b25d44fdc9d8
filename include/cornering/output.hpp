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

/// An output written in pieces and seen only when complete: the pieces go to
/// a temporary file in the same folder, renamed over the path by commit().
/// Destroyed without commit() (an error, an exception), it removes the
/// temporary and leaves the path as it was. "-" streams to standard output; a
/// device or FIFO (-o /dev/null) is written in place; a symbolic link's target
/// is replaced, not the link. Throws OutputError.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  /// Makes the file appear whole under its name.
  void commit();

 private:
  std::string path_;
  std::string target_;
  std::string temporary_;
  int fd_ = -1;
  bool committed_ = false;
};

/// `text` as one printable line: control characters (a newline or an escape
/// sequence a user typed) are written as \n, \t, \r or \xHH, so a message
/// that quotes input stays one line and cannot drive the terminal.
std::string printable_line(std::string_view text);

/// Checks early that `path` can be written (its folder exists and is
/// writable), so a long computation does not end in an I/O error. Throws
/// OutputError. "-" always passes.
void check_output_path(const std::string& path);

}  // namespace cornering
