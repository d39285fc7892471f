#include "sys/block_file.h"

#include <fcntl.h>
#include <pbpr/error.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace pbpr::sys {

BlockFile::BlockFile(const std::string& path, std::uint64_t offset)
    : path_(path), position_(offset) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(path + ": cannot open for reading: " + std::strerror(errno));
  if (::lseek(fd_, static_cast<off_t>(offset), SEEK_SET) < 0) {
    const int e = errno;
    ::close(fd_);
    throw Error(path + ": cannot seek to byte " + std::to_string(offset) + ": " + std::strerror(e));
  }
  // One pass from front to back: let the kernel read ahead further.
  ::posix_fadvise(fd_, static_cast<off_t>(offset), 0, POSIX_FADV_SEQUENTIAL);
}

BlockFile::~BlockFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t BlockFile::read(char* dst, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd_, dst + got, n - got);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw Error(path_ + ": read error at byte " + std::to_string(position_ + got) + ": " +
                  std::strerror(errno));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  position_ += got;
  return got;
}

void BlockFile::readExactly(char* dst, std::size_t n) {
  const std::uint64_t start = position_;
  const std::size_t got = read(dst, n);
  if (got != n) {
    // The size was checked against the header before reading: the file
    // shrank while it was read.
    throw Error(path_ + ": truncated while reading: the body should reach byte " +
                std::to_string(start + n) + ", the file ends at byte " +
                std::to_string(start + got));
  }
}

}  // namespace pbpr::sys
