// What the app's fuzz targets share: the fuzzer's bytes cut into the parts of a multi-file
// input, a scratch directory of the process's own, and the invariant check. Like the library's
// targets (tests/fuzz/fuzz_input.hpp), a target returns normally when the input was accepted
// and its invariants hold, or when it was refused with the app's error type; anything else
// aborts, which libFuzzer (or the corpus replay of the CI build) records as a failure.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace spd_fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// The input's bytes cut at each line "====" (the corpus files are readable text): exactly
/// `parts` parts, missing ones empty, the rest of the input in the last one.
inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size, std::size_t parts) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view cut = "\n====\n";
  std::vector<std::string> out;
  std::size_t at = 0;
  while (out.size() + 1 < parts) {
    const std::size_t next = all.find(cut, at);
    if (next == std::string_view::npos) break;
    out.emplace_back(all.substr(at, next - at));
    at = next + cut.size();
  }
  out.emplace_back(at <= all.size() ? all.substr(at) : std::string_view());
  out.resize(parts);
  return out;
}

/// Removes the scratch directories (below) of processes that no longer run: a target that
/// crashed (the finding libFuzzer reports) never reached its atexit. Their names carry the pid;
/// kill(pid, 0) failing with ESRCH says that process is gone.
inline void remove_stale_scratch_dirs(const std::filesystem::path& tmp) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(tmp, ec)) {
    const std::string name = entry.path().filename().string();
    constexpr std::string_view kPrefix = "spd_fuzz_";
    if (name.compare(0, kPrefix.size(), kPrefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + kPrefix.size(), nullptr, 10);
    if (pid > 0 && pid != long(::getpid()) && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove_all(entry.path(), ec);
  }
}

/// A directory of this process's own under the system's temporary directory,
/// spd_fuzz_<pid>_<6 characters mkdtemp fills in>, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path tmp = std::filesystem::temp_directory_path();
    remove_stale_scratch_dirs(tmp);
    std::string name = (tmp / ("spd_fuzz_" + std::to_string(::getpid()) + "_XXXXXX")).string();
    if (!::mkdtemp(name.data())) fail("cannot create a scratch directory");
    return std::filesystem::path(name);
  }();
  static const bool cleanup = (std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }), true);
  (void)cleanup;
  return dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  // POSIX calls rather than an ofstream: the stream's buffer (allocated and filled by ASan on
  // each open) cost more than the write.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail("cannot write " + path.string());
  for (std::size_t at = 0; at < bytes.size();) {
    const ssize_t put = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (put <= 0) fail("cannot write " + path.string());
    at += std::size_t(put);
  }
  ::close(fd);
}

}  // namespace spd_fuzz
