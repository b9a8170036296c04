// Writing an output file whole or not at all (see atomic_write.hpp).
#include "kbc/sim/atomic_write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace kbc::sim {

namespace {

WriteStatus failure(int code, const std::string& path, const std::string& what, int error) {
  WriteStatus status;
  status.code = code;
  status.message = path + ": error: " + what + (error ? std::string(": ") + std::strerror(error) : std::string());
  return status;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// A name for the temporary next to `path`: DIR/.NAME.kbc-PID-N, hidden, in the same file system as `path`.
std::string temporary_beside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".kbc-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

WriteStatus write_all(int fd, const std::string& path, std::string_view contents) {
  while (!contents.empty()) {
    const ssize_t written = ::write(fd, contents.data(), contents.size());
    if (written < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      return failure(write_io_error, path, "cannot write", error);
    }
    contents.remove_prefix(static_cast<std::size_t>(written));
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    if (error != EINVAL) return failure(write_io_error, path, "cannot write", error);  // EINVAL: fd cannot sync
  }
  return {};
}

WriteStatus write_file_atomically(const std::string& path, std::string_view contents) {
  struct stat existing {};
  if (path.empty()) return failure(write_cannot_create, "(empty path)", "cannot create a file without a name", 0);
  if (::lstat(path.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode) && !S_ISLNK(existing.st_mode))
    return failure(write_cannot_create, path, std::string("is ") + kind_of(existing.st_mode) + ", not replaced", 0);

  std::string temporary;
  int fd = -1, error = 0;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary = temporary_beside(path);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    error = errno;
    if (fd < 0 && error != EEXIST && error != EINTR) break;
  }
  if (fd < 0) return failure(write_cannot_create, path, "cannot create its temporary " + temporary, error);

  WriteStatus status = write_all(fd, path, contents);
  struct stat written {};
  if (status && ::fstat(fd, &written) != 0) {
    error = errno;
    status = failure(write_io_error, path, "cannot write", error);
  }
  if (::close(fd) != 0 && status) {
    error = errno;
    status = failure(write_io_error, path, "cannot write", error);
  }
  if (status && ::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    status = failure(write_cannot_create, path, "cannot put " + temporary + " in its place", error);
  }
  if (!status) {
    ::unlink(temporary.c_str());
    return status;
  }
  status.file = {written.st_dev, written.st_ino};
  return status;
}

bool is_written_file(const std::string& path, const WrittenFile& file) {
  struct stat now {};
  return ::lstat(path.c_str(), &now) == 0 && S_ISREG(now.st_mode) && now.st_dev == file.device &&
         now.st_ino == file.inode;
}

}  // namespace kbc::sim
