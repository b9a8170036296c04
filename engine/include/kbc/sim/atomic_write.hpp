// Writing an output file whole or not at all: every file kbc writes (summary.json, trace.csv, plot.gp,
// sweep.csv, sweep.json, --save-learned, kbc compile's C++) goes through write_file_atomically.
#pragma once

#include <sys/types.h>

#include <string>
#include <string_view>

namespace kbc::sim {

inline constexpr int write_cannot_create = 73;  // the file (or its temporary) cannot be created or put in place
inline constexpr int write_io_error = 74;       // writing, syncing or closing it failed (a full disk, an I/O error)

// The file a successful write left at its path (lstat's device and inode), to check it is still that one.
struct WrittenFile {
  dev_t device = 0;
  ino_t inode = 0;
};

struct WriteStatus {
  int code = 0;         // 0 written, else write_cannot_create or write_io_error
  std::string message;  // when not written: "PATH: error: WHAT: REASON"
  WrittenFile file;     // when written
  explicit operator bool() const { return code == 0; }
};

// Writes `contents` to a new file in path's directory (created exclusively, never through a link) and
// renames it to `path` after every byte is written and synced; on any failure the temporary is removed and
// `path` is untouched. Replaces a regular file or a symbolic link (the link itself, never what it points
// to); refuses a directory, device, FIFO or socket at `path` (write_cannot_create), so it never writes
// into a device nor blocks on a FIFO.
WriteStatus write_file_atomically(const std::string& path, std::string_view contents);

// Writes all of `contents` to the open descriptor `fd` and syncs it; `path` names it in the message. The
// step of write_file_atomically that meets a full disk (ENOSPC) or an I/O error: write_io_error.
WriteStatus write_all(int fd, const std::string& path, std::string_view contents);

// Whether `path` is, without following a link, the regular file `file` that a write left there.
bool is_written_file(const std::string& path, const WrittenFile& file);

}  // namespace kbc::sim
