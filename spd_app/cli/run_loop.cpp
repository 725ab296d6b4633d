#include "cli/run_loop.hpp"

#include <chrono>
#include <csignal>
#include <stdexcept>

namespace spd::cli {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

InterruptGuard::InterruptGuard() {
  g_interrupted.store(false);
  old_int_ = std::signal(SIGINT, on_interrupt);
  old_term_ = std::signal(SIGTERM, on_interrupt);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

bool InterruptGuard::interrupted() { return g_interrupted.load(); }

std::optional<CheckpointBlobs> restore_latest(RunDirectory& dir, std::initializer_list<const char*> required,
                                              long long* step) {
  const auto latest = dir.checkpoints().latest();
  if (!latest) {
    dir.metrics().truncate(0);
    dir.log().log("resume: no complete checkpoint yet, starting from the beginning");
    return std::nullopt;
  }
  CheckpointBlobs blobs = dir.checkpoints().load(*latest);
  for (const char* name : required)
    if (blobs.find(name) == blobs.end())
      throw std::runtime_error("checkpoint step_" + std::to_string(*latest) + " lacks " + name);
  if (step) *step = *latest;
  return blobs;
}

}  // namespace spd::cli
