#pragma once
// The processes that share one run (MPI ranks under mpirun, or this process alone): what the
// rounds schedule of pretraining exchanges between them, as byte strings, so the layers that
// use it need no MPI headers. Every call is collective: each process makes the same calls in the
// same order. docs/spd_app.md, "Skills in parallel".
#include <string>
#include <vector>

namespace spd {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const = 0;  // 0 .. size() - 1; rank 0 writes the run directory
  virtual int size() const = 0;
  // Every process's bytes, in rank order, on every process.
  virtual std::vector<std::string> allgather(const std::string& mine) = 0;
  // Every process's bytes, in rank order, on root; empty elsewhere.
  virtual std::vector<std::string> gather(const std::string& mine, int root) = 0;
  // root's bytes on every process (`bytes` is read on root only).
  virtual std::string broadcast(const std::string& bytes, int root) = 0;
  // Whether any process passed true (e.g. "interrupted"), on every process.
  virtual bool any(bool flag) = 0;
  // Seconds spent inside the calls above so far (the communication time of a run).
  virtual double seconds() const = 0;
};

// This process alone: every call returns at once.
class SingleProcess final : public ProcessGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> allgather(const std::string& mine) override { return {mine}; }
  std::vector<std::string> gather(const std::string& mine, int) override { return {mine}; }
  std::string broadcast(const std::string& bytes, int) override { return bytes; }
  bool any(bool flag) override { return flag; }
  double seconds() const override { return 0.0; }
};

}  // namespace spd
