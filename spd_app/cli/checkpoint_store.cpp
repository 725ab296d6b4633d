#include "cli/checkpoint_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "cli/atomic_file.hpp"

namespace spd::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "MANIFEST";
constexpr const char* kMagic = "spd_app checkpoint v1";

std::string step_name(long long step) { return "step_" + std::to_string(step); }

// Only the canonical spelling counts, so step_050000 (not ours) is never taken for step_50000.
std::optional<long long> parse_step_name(const std::string& name) {
  if (name.rfind("step_", 0) != 0) return std::nullopt;
  long long step = -1;
  const char* begin = name.data() + 5;
  const char* end = name.data() + name.size();
  const auto [ptr, ec] = std::from_chars(begin, end, step);
  if (ec != std::errc() || ptr != end || step < 0 || step_name(step) != name) return std::nullopt;
  return step;
}

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

bool valid_blob_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name == kManifest) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

struct ManifestEntry {
  std::string name;
  std::uintmax_t size = 0;
  std::string hash;
};

// The entries of dir's MANIFEST when it is complete and names `step`; nullopt otherwise.
std::optional<std::vector<ManifestEntry>> read_manifest(const fs::path& dir, long long step) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / kManifest, ec)) return std::nullopt;
  std::string text;
  try {
    text = read_file(dir / kManifest);
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kMagic) return std::nullopt;
  if (!std::getline(in, line) || line != "step " + std::to_string(step)) return std::nullopt;
  std::vector<ManifestEntry> entries;
  while (std::getline(in, line)) {
    if (line == "end") return entries;
    std::istringstream fields(line);
    std::string word;
    ManifestEntry e;
    if (!(fields >> word >> e.name >> e.size >> e.hash) || word != "blob") return std::nullopt;
    // Only the names save() writes: a name such as "../step_1/a" would read a file outside the
    // checkpoint (found by tests/fuzz/app/fuzz_app_checkpoint, docs/reliability.md).
    if (!valid_blob_name(e.name)) return std::nullopt;
    entries.push_back(std::move(e));
  }
  return std::nullopt;  // no "end": not written completely
}

bool complete(const fs::path& dir, long long step) {
  const auto entries = read_manifest(dir, step);
  if (!entries) return false;
  for (const auto& e : *entries) {
    std::error_code ec;
    const auto size = fs::file_size(dir / e.name, ec);
    if (ec || size != e.size) return false;
  }
  return true;
}

// Leftovers of saves: interrupted builds and replaced checkpoints not yet deleted (this store's
// naming), temporaries of the `latest` pointer (write_file_atomic's).
bool is_own_temporary(const std::string& name) {
  return name.rfind(".tmp-step_", 0) == 0 || name.rfind(".old-step_", 0) == 0 ||
         (name.rfind(".latest.", 0) == 0 && is_temporary_name(name));
}

[[noreturn]] void fail_errno(const std::string& what, const fs::path& path, int error) {
  throw std::runtime_error("cannot " + what + " '" + path.string() + "': " + std::strerror(error));
}

// Steps of every step_<N>/ directory in dir, complete or not, ascending.
std::vector<long long> step_dirs(const fs::path& dir) {
  std::vector<long long> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (const auto step = parse_step_name(entry.path().filename().string()); step && entry.is_directory(ec))
      found.push_back(*step);
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

CheckpointStore::CheckpointStore(fs::path dir, int keep) : dir_(std::move(dir)), keep_(keep) {
  if (keep_ < 1) throw std::invalid_argument("CheckpointStore: keep must be >= 1 (got " + std::to_string(keep) + ")");
}

void CheckpointStore::save(long long step, const CheckpointBlobs& blobs) {
  if (step < 0) throw std::invalid_argument("CheckpointStore::save: step must be >= 0 (got " + std::to_string(step) + ")");
  for (const auto& [name, bytes] : blobs)
    if (!valid_blob_name(name))
      throw std::invalid_argument("CheckpointStore::save: invalid blob name '" + name +
                                  "' (letters, digits, _ - . ; not starting with '.'; not MANIFEST)");
  fs::create_directories(dir_);
  remove_temporaries();

  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  const fs::path tmp = dir_ / (".tmp-" + step_name(step) + "-" + pid);
  fs::create_directory(tmp);
  try {
    std::string manifest = std::string(kMagic) + "\nstep " + std::to_string(step) + "\n";
    for (const auto& [name, bytes] : blobs) {
      write_file_synced(tmp / name, bytes);
      manifest += "blob " + name + " " + std::to_string(bytes.size()) + " " + hex(fnv1a(bytes)) + "\n";
    }
    manifest += "end\n";
    write_file_synced(tmp / kManifest, manifest);
    fsync_directory(tmp);
  } catch (...) {
    // A failed write (a full disk: ENOSPC) leaves the older checkpoints as they were; the
    // partial one is removed so that it gives its space back (docs/reliability.md).
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }

  const fs::path final_dir = dir_ / step_name(step);
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    // Swap in one step, so step_<N> is always a complete checkpoint (old or new).
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, final_dir.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS) fail_errno("replace checkpoint", final_dir, errno);
      // File systems without RENAME_EXCHANGE: move the old one aside first; it stays on disk
      // (under .old-) until the new one is in place.
      const fs::path old = dir_ / (".old-" + step_name(step) + "-" + pid);
      fs::rename(final_dir, old);
      fs::rename(tmp, final_dir);
      fs::remove_all(old);
    } else {
      fs::remove_all(tmp);  // now holds the replaced checkpoint
    }
  } else {
    fs::rename(tmp, final_dir);
  }
  fsync_directory(dir_);
  write_file_atomic(dir_ / "latest", step_name(step) + "\n");

  std::vector<long long> all = steps();
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep_) < all.size(); ++i)
    fs::remove_all(dir_ / step_name(all[i]));
}

void CheckpointStore::remove_temporaries() const {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir_))
    if (is_own_temporary(entry.path().filename().string())) fs::remove_all(entry.path());
}

std::vector<long long> CheckpointStore::steps() const {
  std::vector<long long> found = step_dirs(dir_);
  std::erase_if(found, [&](long long step) { return !complete(dir_ / step_name(step), step); });
  return found;
}

std::optional<NewestCheckpoint> CheckpointStore::load_newest_valid() const {
  const std::vector<long long> all = step_dirs(dir_);  // complete or not: a damaged one is reported
  if (all.empty()) return std::nullopt;
  NewestCheckpoint found;
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    const long long step = *it;
    try {
      found.blobs = load(step);
      found.step = step;
      return found;
    } catch (const std::exception& e) {
      found.skipped.push_back(step_name(step) + ": " + e.what());
    }
  }
  std::string list;
  for (const std::string& s : found.skipped) list += "\n  " + s;
  throw std::runtime_error("no checkpoint in '" + dir_.string() + "' can be loaded (nothing was deleted):" + list);
}

std::optional<long long> CheckpointStore::latest() const {
  const auto all = steps();
  if (all.empty()) return std::nullopt;
  return all.back();
}

CheckpointBlobs CheckpointStore::load(long long step) const {
  const fs::path dir = dir_ / step_name(step);
  const auto entries = read_manifest(dir, step);
  if (!entries)
    throw std::runtime_error("checkpoint '" + dir.string() + "' does not exist or is incomplete (no valid MANIFEST)");
  CheckpointBlobs blobs;
  for (const auto& e : *entries) {
    std::string bytes = read_file(dir / e.name);
    if (bytes.size() != e.size || hex(fnv1a(bytes)) != e.hash)
      throw std::runtime_error("checkpoint '" + dir.string() + "': blob '" + e.name +
                               "' is corrupt (size or hash differs from the MANIFEST)");
    blobs.emplace(e.name, std::move(bytes));
  }
  return blobs;
}

}  // namespace spd::cli
