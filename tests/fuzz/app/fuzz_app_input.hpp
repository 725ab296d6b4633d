// What the app's fuzz targets share: the fuzzer's bytes cut into the parts of a multi-file
// input, a scratch directory of the process's own, and the invariant check. Like the library's
// targets (tests/fuzz/fuzz_input.hpp), a target returns normally when the input was accepted
// and its invariants hold, or when it was refused with the app's error type; anything else
// aborts, which libFuzzer (or the corpus replay of the CI build) records as a failure.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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

/// A directory of this process's own under the system's temporary directory (mkdtemp fills in
/// the template's trailing X's), removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string name = (std::filesystem::temp_directory_path() / "spd_fuzz_XXXXXX").string();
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
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) fail("cannot write " + path.string());
}

}  // namespace spd_fuzz
