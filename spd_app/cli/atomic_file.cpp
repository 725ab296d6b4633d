#include "cli/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace spd::cli {

namespace {

constexpr std::string_view kTemporaryTag = ".tmp-";

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, int error) {
  throw std::runtime_error("cannot " + what + " '" + path.string() + "': " + std::strerror(error));
}

void write_all(int fd, std::string_view bytes, const std::filesystem::path& path) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      fail("write", path, error);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void write_and_sync(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", path, errno);
  write_all(fd, bytes, path);
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail("fsync", path, error);
  }
  if (::close(fd) != 0) fail("close", path, errno);
}

}  // namespace

void write_file_synced(const std::filesystem::path& path, std::string_view bytes) { write_and_sync(path, bytes); }

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string name = ".";
  name += path.filename().string();
  name += kTemporaryTag;
  name += std::to_string(static_cast<long>(::getpid()));
  return dir / name;
}

bool is_temporary_name(std::string_view name) {
  const std::size_t at = name.rfind(kTemporaryTag);
  const std::size_t digits = at == std::string_view::npos ? 0 : at + kTemporaryTag.size();
  return name.size() > 1 && name[0] == '.' && at != std::string_view::npos && at > 1 && digits < name.size() &&
         name.find_first_not_of("0123456789", digits) == std::string_view::npos;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const std::filesystem::path tmp = temporary_path(path);
  try {
    write_and_sync(tmp, bytes);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    fail("rename a temporary file onto", path, error);
  }
  fsync_directory(dir);
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail("open directory", dir, errno);
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) fail("fsync directory", dir, error);
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("open", path, errno ? errno : ENOENT);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail("read", path, errno ? errno : EIO);
  return text.str();
}

}  // namespace spd::cli
