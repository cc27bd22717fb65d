#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "vela/error.h"

namespace vela::io {
namespace {

std::string system_error(const std::string& path, const std::string& doing) {
  return path + ": cannot " + doing + ": " + std::strerror(errno);
}

void refuse_non_regular(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    throw Error(path + ": exists and is not a regular file; refusing to replace it");
}

void write_all(int fd, std::span<const uint8_t> bytes, const std::string& temp) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(system_error(temp, "write"));
    done += size_t(n);
  }
}

// Makes the rename itself durable; best effort (some file systems refuse).
void sync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_file_atomically(const std::string& path, std::span<const uint8_t> bytes) {
  refuse_non_regular(path);
  const std::filesystem::path target(path);
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  std::string temp = (target.has_parent_path() ? folder + "/" : std::string()) + "." +
                     target.filename().string() + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw Error(system_error(path, "create a temporary file in '" + folder + "'"));
  bool closed = false;
  try {
    (void)::fchmod(fd, 0644);  // mkstemp makes it 0600; a failure only leaves it private
    write_all(fd, bytes, temp);
    if (::fsync(fd) != 0) throw Error(system_error(temp, "flush to disk"));
    closed = true;
    if (::close(fd) != 0) throw Error(system_error(temp, "close"));
  } catch (...) {
    if (!closed) ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string message = system_error(path, "replace with '" + temp + "'");
    ::unlink(temp.c_str());
    throw Error(message);
  }
  sync_folder(folder);
}

std::vector<uint8_t> read_file(const std::string& path, uint64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(system_error(path, "open"));
  std::vector<uint8_t> bytes;
  try {
    struct stat info;
    if (::fstat(fd, &info) != 0) throw Error(system_error(path, "stat"));
    if (!S_ISREG(info.st_mode)) throw Error(path + ": not a regular file");
    if (uint64_t(info.st_size) > max_bytes)
      throw Error(path + ": " + std::to_string(info.st_size) + " bytes exceed the limit of " +
                  std::to_string(max_bytes));
    bytes.resize(size_t(info.st_size));
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw Error(system_error(path, "read"));
      if (n == 0) break;  // shrank while reading: what was read is checked like any file
      done += size_t(n);
    }
    bytes.resize(done);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return bytes;
}

void check_output_is_not_input(const std::string& input, const std::string& output) {
  std::error_code error;
  if (std::filesystem::equivalent(input, output, error))
    throw Error(output + ": is the input file; refusing to overwrite it");
}

}  // namespace vela::io
