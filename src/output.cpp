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

std::string printable_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7F) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 0xF];
    }
  }
  return out;
}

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

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    fd_ = STDOUT_FILENO;
    return;
  }
  check_output_path(path_);
  if (is_special(path_)) {  // a device or FIFO: written in place
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) fail(path_, "cannot open it", errno);
    return;
  }
  target_ = resolved(path_);
  static std::atomic<unsigned> counter{0};
  temporary_ = target_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, "cannot create the temporary file " + temporary_, errno);
}

OutputFile::~OutputFile() {
  if (fd_ >= 0 && fd_ != STDOUT_FILENO) ::close(fd_);
  if (!temporary_.empty() && !committed_) ::unlink(temporary_.c_str());
}

void OutputFile::write(std::string_view text) {
  if (committed_) throw OutputError("cannot write " + path_ + ": already complete");
  if (!write_all(fd_, text)) fail(path_ == "-" ? "standard output" : path_, "write failed", errno);
}

void OutputFile::commit() {
  if (committed_) return;
  committed_ = true;
  if (fd_ == STDOUT_FILENO) return;
  // No fsync: the rename makes the file appear whole to every reader; durability
  // against a crash of the machine itself is not what this guards.
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
    fail(path_, "write failed", e);
  }
  if (temporary_.empty()) return;
  if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    ::unlink(temporary_.c_str());
    fail(path_, "cannot rename the temporary file into place", e);
  }
}

void write_output(const std::string& path, std::string_view text) {
  OutputFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace cornering
