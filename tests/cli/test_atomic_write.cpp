// Every output file is written whole or not at all (atomic_write.hpp): a full disk is an I/O error (74), a
// device, FIFO or directory in the way is refused (73) without writing into it or blocking, and a link in
// the way is replaced, never followed.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kbc/sim/atomic_write.hpp"

namespace fs = std::filesystem;

namespace {

std::string contents_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh, empty directory for one test.
std::string scratch(const std::string& name) {
  const std::string dir = "/tmp/kbc_test_atomic_write_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries(const std::string& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

bool character_device(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

}  // namespace

TEST_CASE("a write that meets a full disk is an I/O error, 74, with the path and the reason", "[atomic_write]") {
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);  // every write fails with ENOSPC
  REQUIRE(fd >= 0);
  const kbc::sim::WriteStatus status = kbc::sim::write_all(fd, "out/summary.json", "{\"scenario\": \"x\"}\n");
  ::close(fd);
  CHECK_FALSE(status);
  CHECK(status.code == kbc::sim::write_io_error);
  CHECK(status.code == 74);
  CHECK(status.message == "out/summary.json: error: cannot write: " + std::string(std::strerror(ENOSPC)));
}

TEST_CASE("a device, a FIFO or a directory in an output's place is refused, 73, and left as it was", "[atomic_write]") {
  REQUIRE(character_device("/dev/full"));
  const kbc::sim::WriteStatus device = kbc::sim::write_file_atomically("/dev/full", "learned\n");
  CHECK(device.code == kbc::sim::write_cannot_create);
  CHECK(device.message == "/dev/full: error: is a device, not replaced");
  CHECK(character_device("/dev/full"));  // not replaced by a regular file, even as root

  const std::string dir = scratch("fifo");
  const std::string fifo = dir + "/trace.csv";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const kbc::sim::WriteStatus blocked = kbc::sim::write_file_atomically(fifo, "k,axis\n");  // no reader: must not block
  CHECK(blocked.code == 73);
  CHECK(blocked.message == fifo + ": error: is a FIFO, not replaced");
  CHECK(fs::is_fifo(fs::symlink_status(fifo)));

  const kbc::sim::WriteStatus directory = kbc::sim::write_file_atomically(dir, "x");
  CHECK(directory.code == 73);
  CHECK(entries(dir) == 1);  // the FIFO alone: no temporary left behind
}

TEST_CASE("an output is created or replaced whole, a link in its place is replaced, never followed", "[atomic_write]") {
  const std::string dir = scratch("replace");
  const std::string path = dir + "/summary.json";
  const kbc::sim::WriteStatus created = kbc::sim::write_file_atomically(path, "first\n");
  REQUIRE(created);
  CHECK(contents_of(path) == "first\n");
  CHECK(kbc::sim::is_written_file(path, created.file));

  const kbc::sim::WriteStatus replaced = kbc::sim::write_file_atomically(path, "second\n");
  REQUIRE(replaced);
  CHECK(contents_of(path) == "second\n");
  CHECK_FALSE(kbc::sim::is_written_file(path, created.file));  // another file now: the first was not written into

  const std::string victim = dir + "/victim", link = dir + "/trace.csv";
  std::ofstream(victim) << "precious\n";
  fs::create_symlink(victim, link);
  const kbc::sim::WriteStatus through = kbc::sim::write_file_atomically(link, "k,axis\n");
  REQUIRE(through);
  CHECK(contents_of(victim) == "precious\n");
  CHECK(fs::is_regular_file(fs::symlink_status(link)));
  CHECK(contents_of(link) == "k,axis\n");
  CHECK(kbc::sim::is_written_file(link, through.file));
  fs::remove(link);
  fs::create_symlink("/dev/zero", link);
  CHECK_FALSE(kbc::sim::is_written_file(link, through.file));  // a link is never the written file
  CHECK(entries(dir) == 3);                                    // summary.json, victim, trace.csv: no temporaries
}

TEST_CASE("an output whose directory is missing cannot be created, 73, and nothing is left", "[atomic_write]") {
  const std::string dir = scratch("missing");
  const kbc::sim::WriteStatus status = kbc::sim::write_file_atomically(dir + "/no/such/file.yaml", "x");
  CHECK(status.code == 73);
  const std::string path = dir + "/no/such/file.yaml";
  CHECK(status.message.rfind(path + ": error: cannot create its temporary " + dir + "/no/such/.file.yaml.kbc-", 0) ==
        0);
  CHECK(status.message.find(std::strerror(ENOENT)) != std::string::npos);
  CHECK(entries(dir) == 0);
}
