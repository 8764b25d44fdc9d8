#include "cornering/output.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace cornering {

namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path parent = p.parent_path();
  return parent.empty() ? "." : parent.string();
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw OutputError("cannot write " + path + ": " + what + (error ? std::string(": ") + std::strerror(error) : ""));
}

bool write_all(int fd, std::string_view text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

/// A device, a FIFO or a socket (-o /dev/null): written in place, never
/// replaced by a regular file.
bool is_special(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status s = std::filesystem::status(path, ec);
  return !ec && std::filesystem::exists(s) && !std::filesystem::is_regular_file(s) &&
         !std::filesystem::is_directory(s);
}

/// Where a file really is: the target of a symbolic link, so that the link
/// stays a link, else the path itself.
std::string resolved(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : target.string();
}

}  // namespace

void check_output_path(const std::string& path) {
  if (path == "-") return;
  if (path.empty()) throw OutputError("cannot write the output: the file name is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "it is a directory", 0);
  if (is_special(path)) {
    if (::access(path.c_str(), W_OK) != 0) fail(path, "it is not writable", errno);
    return;
  }
  const std::string folder = folder_of(resolved(path));
  if (!std::filesystem::is_directory(folder, ec)) fail(path, "the folder " + folder + " does not exist", 0);
  if (::access(folder.c_str(), W_OK) != 0) fail(path, "the folder " + folder + " is not writable", errno);
}

void write_output(const std::string& path, std::string_view text) {
  if (path == "-") {
    if (!write_all(STDOUT_FILENO, text)) fail("standard output", "write failed", errno);
    return;
  }
  check_output_path(path);
  if (is_special(path)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "cannot open it", errno);
    const bool written = write_all(fd, text);
    const int error = errno;
    if (::close(fd) != 0 || !written) fail(path, "write failed", written ? errno : error);
    return;
  }
  const std::string target = resolved(path);
  static std::atomic<unsigned> counter{0};
  const std::string temporary = target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create the temporary file " + temporary, errno);
  // No fsync: the rename makes the file appear whole to every reader; durability
  // against a crash of the machine itself is not what this guards.
  const bool written = write_all(fd, text);
  const int error = errno;
  if (::close(fd) != 0 || !written) {
    ::unlink(temporary.c_str());
    fail(path, "write failed", written ? errno : error);
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int e = errno;
    ::unlink(temporary.c_str());
    fail(path, "cannot rename the temporary file into place", e);
  }
}

}  // namespace cornering
