#include "nmpc_sim/common/regular_file.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace nmpc {
namespace {

std::string TypeOf(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string SizeText(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    return fmt::format("{} MiB", bytes >> 20);
  return fmt::format("{} bytes", bytes);
}

}  // namespace

std::string DescribeFileType(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "missing";
  return TypeOf(st.st_mode);
}

std::string ReadRegularFile(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error(fmt::format("{}: cannot open file ({})", path, std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(
        fmt::format("{}: expected a regular file, found {}", path, TypeOf(st.st_mode)));
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw std::runtime_error(fmt::format("{}: the file has {} bytes, more than the limit of {}",
                                         path, static_cast<long long>(st.st_size),
                                         SizeText(max_bytes)));
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(fmt::format("{}: cannot open file ({})", path, std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error(
        fmt::format("{}: expected a regular file, found {}", path, TypeOf(st.st_mode)));
  std::string out;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: cannot read ({})", path, std::strerror(errno)));
    }
    if (n == 0) break;
    // The file may have grown since the stat: the bound holds for what is read.
    if (out.size() + static_cast<std::size_t>(n) > max_bytes)
      throw std::runtime_error(
          fmt::format("{}: the file is larger than the limit of {}", path, SizeText(max_bytes)));
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace nmpc
