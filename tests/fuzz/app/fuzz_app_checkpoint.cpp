// Fuzz target: reading checkpoints back (cli/checkpoint_store.hpp: MANIFEST, blob sizes and
// hashes, resume's newest-valid rule) and the blob readers of the models and optimisers
// (nn/optim.hpp: parameter tables, Adam and RMSprop states). The input is cut into `latest`,
// step_2's MANIFEST and two blobs, and step_1's MANIFEST and one blob. Either a checkpoint
// loads, with exactly the bytes on disk and the newer damaged one named as skipped, or
// std::runtime_error names every checkpoint; nothing on disk is changed. A blob that does not
// fit the parameters is refused with std::runtime_error.
#include <fcntl.h>
#include <unistd.h>

#include <map>
#include <sstream>
#include <string>

#include "cli/checkpoint_store.hpp"
#include "fuzz_app_input.hpp"
#include "nn/optim.hpp"

namespace fs = std::filesystem;

namespace {

// Every regular file below `dir` by its path relative to it, with its bytes. Read with plain
// POSIX calls and named by cutting the prefix: std::filesystem::relative (two canonical paths
// per file) and an ifstream per file were over half of the target's time.
std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> files;
  const std::size_t prefix = dir.native().size() + 1;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string bytes;
    const int fd = ::open(e.path().c_str(), O_RDONLY);
    spd_fuzz::require(fd >= 0, "cannot open " + e.path().string());
    char buf[4096];
    for (ssize_t got; (got = ::read(fd, buf, sizeof buf)) > 0;) bytes.append(buf, std::size_t(got));
    ::close(fd);
    files[e.path().native().substr(prefix)] = std::move(bytes);
  }
  return files;
}

// The blob readers: a blob is refused (std::runtime_error) unless it fits these parameters.
void read_blob(const std::string& bytes) {
  using spd::nn::Matrix;
  spd::nn::Parameter w{"w", Matrix::Zero(2, 3), Matrix::Zero(2, 3)};
  spd::nn::Parameter b{"b", Matrix::Zero(3, 1), Matrix::Zero(3, 1)};
  const spd::nn::ParameterList params = {&w, &b};
  auto attempt = [&](auto&& load) {
    std::istringstream in(bytes);
    try {
      load(in);
    } catch (const std::runtime_error&) {
    }
  };
  attempt([&](std::istream& in) { spd::nn::load_parameters(in, params); });
  attempt([&](std::istream& in) { spd::nn::Adam(params, {}).load_state(in); });
  attempt([&](std::istream& in) { spd::nn::RMSprop(params, {}).load_state(in); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto parts = spd_fuzz::split_parts(data, size, 6);
  const fs::path dir = spd_fuzz::scratch_dir() / "checkpoints";
  // The directories once; each input rewrites all six files, and the check below that nothing
  // else appeared or changed keeps the inputs independent.
  static const bool made = [&] {
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir / "step_2");
    fs::create_directories(dir / "step_1");
    return true;
  }();
  (void)made;
  const std::map<std::string, std::string> before = {
      {"latest", parts[0]},          {"step_2/MANIFEST", parts[1]}, {"step_2/a.bin", parts[2]},
      {"step_2/b.bin", parts[3]},    {"step_1/MANIFEST", parts[4]}, {"step_1/a.bin", parts[5]}};
  for (const auto& [name, bytes] : before) spd_fuzz::write_file(dir / name, bytes);

  const spd::cli::CheckpointStore store(dir, 2);
  for (const long long step : store.steps()) spd_fuzz::require(step == 1 || step == 2, "steps() invented a step");
  try {
    const auto found = store.load_newest_valid();
    spd_fuzz::require(found.has_value(), "load_newest_valid found no step_<N>/ although two exist");
    spd_fuzz::require(found->step == 1 || found->step == 2, "load_newest_valid loaded an unknown step");
    spd_fuzz::require(found->skipped.size() == std::size_t(found->step == 1 ? 1 : 0),
                      "load_newest_valid: the skipped list does not name the newer checkpoint");
    if (found->step == 1) spd_fuzz::require(found->skipped[0].rfind("step_2: ", 0) == 0, "skipped entry names no step");
    const std::string sub = "step_" + std::to_string(found->step) + "/";
    for (const auto& [name, bytes] : found->blobs) {
      const auto it = before.find(sub + name);
      spd_fuzz::require(it != before.end() && it->second == bytes, "a loaded blob differs from the file " + name);
      read_blob(bytes);
    }
    spd_fuzz::require(store.load(found->step) == found->blobs, "load() and load_newest_valid() disagree");
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    spd_fuzz::require(why.find("step_2") != std::string::npos && why.find("step_1") != std::string::npos,
                      "the error does not name both checkpoints: " + why);
  }
  spd_fuzz::require(listing(dir) == before, "reading the checkpoints changed what is on disk");
  // The blobs' readers on the raw parts too (a checkpoint need not be valid to reach them).
  read_blob(parts[2]);
  read_blob(parts[5]);
  return 0;
}
