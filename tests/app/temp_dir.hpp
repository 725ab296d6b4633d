#pragma once
// What the tests of the spd_app command share: a scratch directory under the system's temp
// directory, removed with everything in it when the test ends; a whole-file reader; running the
// built spd_app; a substring check; a configuration's first problem; the smallest networks a command's run is tested with.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace spd::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "spd_test") {
    static int n = 0;
    path = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  // Writes a file in the directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return path / name;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// The first problem x.is_valid reports, "" when x is valid (the validity convention:
// common/validity.hpp), so tests can compare messages.
template <class T>
std::string problem_of(const T& x) {
  std::string why;
  return x.is_valid(&why) ? std::string() : why;
}

inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Overrides for a short run with tiny networks, one thread and a 2-episode test phase (the leading
// space lets it follow a command line).
inline const std::string kTinyRun =
    " run.threads=1 qmix.rnn_hidden_dim=8 qmix.mixing_embed_dim=4 qmix.hypernet_embed=8 qmix.batch_size=2"
    " qmix.buffer_size=20 run.test_nepisode=2";

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs the built spd_app (SPD_APP_EXE) with args through the shell; returns its exit status and,
// when err / out are given, what it wrote to stderr / stdout.
inline int run_exe(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
  TempDir tmp;
  const std::filesystem::path err_file = tmp.path / "stderr.txt", out_file = tmp.path / "stdout.txt";
  const std::string command = std::string(SPD_APP_EXE) + " " + args + " >" + (out ? out_file.string() : "/dev/null") +
                              " 2>" + err_file.string();
  const int status = std::system(command.c_str());
  if (err) *err = slurp(err_file);
  if (out) *out = slurp(out_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace spd::test
