#pragma once
// checkpoints/ of a run: each checkpoint a directory step_<N>/ of named blobs plus a MANIFEST
// (sizes and hashes), built under a temporary name and renamed into place, so a checkpoint
// either exists completely or not at all; `latest` names the newest one for people and tools.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace spd::cli {

// Blob name -> bytes. Names: letters, digits, _ - . (not starting with '.'), not "MANIFEST".
using CheckpointBlobs = std::map<std::string, std::string>;

// What load_newest_valid found: the checkpoint it loaded, and the newer ones it passed over.
struct NewestCheckpoint {
  long long step = 0;
  CheckpointBlobs blobs;
  std::vector<std::string> skipped;  // "step_<N>: <why>", newest first
};

class CheckpointStore {
 public:
  // dir is created on the first save; keep >= 1 is how many complete checkpoints survive.
  CheckpointStore(std::filesystem::path dir, int keep);

  // Writes step_<step>/ (replacing an existing step_<step>/ atomically), then `latest`, then
  // deletes the oldest complete checkpoints beyond `keep`. A crash at any point leaves the
  // previous checkpoints intact. Throws std::invalid_argument for a bad step or blob name,
  // std::runtime_error for an I/O failure.
  void save(long long step, const CheckpointBlobs& blobs);
  // Removes what interrupted saves left (partial builds, replaced checkpoints not yet deleted);
  // save() does it too. For a resume that saves nothing (the run had finished).
  void remove_temporaries() const;
  // The newest complete checkpoint's step; a save interrupted by a crash is ignored.
  std::optional<long long> latest() const;
  // Steps of the complete checkpoints, ascending.
  std::vector<long long> steps() const;
  // The blobs of step_<step>/, checked against the MANIFEST (sizes and hashes); throws
  // std::runtime_error naming the checkpoint when it is missing, incomplete or corrupt.
  CheckpointBlobs load(long long step) const;
  // Resume's one rule for damage: tries every step_<N>/ newest first and returns the first that
  // loads (MANIFEST, sizes and hashes check), with why each newer one did not. nullopt when
  // there is no step_<N>/ at all; throws std::runtime_error naming every one and its problem
  // when none loads. Deletes nothing.
  std::optional<NewestCheckpoint> load_newest_valid() const;

  const std::filesystem::path& dir() const { return dir_; }
  int keep() const { return keep_; }

 private:
  std::filesystem::path dir_;
  int keep_;
};

}  // namespace spd::cli
