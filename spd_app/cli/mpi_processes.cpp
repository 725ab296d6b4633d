#include "cli/mpi_processes.hpp"

#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/errors.hpp"

#ifdef SPD_WITH_MPI
#include <mpi.h>
#endif

namespace spd::cli {

namespace {

// The process count mpirun announces (Open MPI, MPICH's PMI), or 0 when none did.
int announced_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

#ifdef SPD_WITH_MPI

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(code, text, &len);
  throw std::runtime_error(std::string("MPI ") + what + " failed: " + std::string(text, std::size_t(len)));
}

// MPI counts are int: the parts of one exchange must stay below 2 GiB together.
int count_of(std::uint64_t bytes, const char* what) {
  if (bytes > std::uint64_t(INT_MAX))
    throw std::runtime_error(std::string("MPI ") + what + ": " + std::to_string(bytes) +
                             " bytes in one exchange (over 2 GiB); run on more processes");
  return static_cast<int>(bytes);
}

class MpiWorld final : public ProcessGroup {
 public:
  MpiWorld() {
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "Comm_size");
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> allgather(const std::string& mine) override {
    const Timer t(seconds_);
    std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size_));
    std::uint64_t n = mine.size();
    check(MPI_Allgather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD), "Allgather");
    std::vector<int> counts, displs;
    const std::string all = layout(sizes, counts, displs, "allgather");
    std::string buf(all.size(), '\0');
    check(MPI_Allgatherv(mine.data(), count_of(n, "allgather"), MPI_CHAR, buf.data(), counts.data(), displs.data(),
                         MPI_CHAR, MPI_COMM_WORLD),
          "Allgatherv");
    return split(buf, counts, displs);
  }

  std::vector<std::string> gather(const std::string& mine, int root) override {
    const Timer t(seconds_);
    std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size_));
    std::uint64_t n = mine.size();
    check(MPI_Gather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, root, MPI_COMM_WORLD), "Gather");
    std::vector<int> counts, displs;
    std::string buf;
    if (rank_ == root) buf.assign(layout(sizes, counts, displs, "gather").size(), '\0');
    check(MPI_Gatherv(mine.data(), count_of(n, "gather"), MPI_CHAR, buf.data(), counts.data(), displs.data(), MPI_CHAR,
                      root, MPI_COMM_WORLD),
          "Gatherv");
    if (rank_ != root) return {};
    return split(buf, counts, displs);
  }

  std::string broadcast(const std::string& bytes, int root) override {
    const Timer t(seconds_);
    std::uint64_t n = rank_ == root ? bytes.size() : 0;
    check(MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD), "Bcast");
    std::string out = rank_ == root ? bytes : std::string(std::size_t(n), '\0');
    for (std::uint64_t at = 0; at < n;) {  // in pieces below MPI's int count
      const int piece = static_cast<int>(std::min<std::uint64_t>(n - at, 1u << 30));
      check(MPI_Bcast(out.data() + at, piece, MPI_CHAR, root, MPI_COMM_WORLD), "Bcast");
      at += std::uint64_t(piece);
    }
    return out;
  }

  bool any(bool flag) override {
    const Timer t(seconds_);
    int mine = flag ? 1 : 0, result = 0;
    check(MPI_Allreduce(&mine, &result, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "Allreduce");
    return result != 0;
  }

  double seconds() const override { return seconds_; }

 private:
  struct Timer {
    explicit Timer(double& total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
    ~Timer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
    double& total_;
    std::chrono::steady_clock::time_point t0_;
  };
  // counts and displacements of the parts; returns a string of their total size
  static std::string layout(const std::vector<std::uint64_t>& sizes, std::vector<int>& counts, std::vector<int>& displs,
                            const char* what) {
    std::uint64_t total = 0;
    for (const std::uint64_t s : sizes) {
      counts.push_back(count_of(s, what));
      displs.push_back(count_of(total, what));
      total += s;
    }
    count_of(total, what);
    return std::string(std::size_t(total), '\0');
  }
  static std::vector<std::string> split(const std::string& buf, const std::vector<int>& counts,
                                        const std::vector<int>& displs) {
    std::vector<std::string> parts;
    for (std::size_t r = 0; r < counts.size(); ++r) parts.emplace_back(buf.substr(std::size_t(displs[r]), std::size_t(counts[r])));
    return parts;
  }
  int rank_ = 0, size_ = 1;
  double seconds_ = 0.0;
};

#endif

}  // namespace

bool built_with_mpi() {
#ifdef SPD_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::string mpi_launch_problem(int announced, bool with_mpi) {
  if (announced <= 1 || with_mpi) return {};
  return "mpirun started " + std::to_string(announced) +
         " copies of spd_app, but this spd_app was built without MPI, so each would run the whole job alone; "
         "rebuild with MPI (install libopenmpi-dev: CMake finds it, or -DGWOT_WITH_MPI=ON), or run without mpirun "
         "(url.workers threads)";
}

RunProcesses::RunProcesses() {
  const int announced = announced_size();
  if (const std::string why = mpi_launch_problem(announced, built_with_mpi()); !why.empty()) throw UsageError(why);
  if (announced <= 0) return;
#ifdef SPD_WITH_MPI
  int provided = 0;
  // Only the main thread talks to MPI (after a round's workers have joined).
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "Init_thread");
  world_ = std::make_unique<MpiWorld>();
  if (world_->size() == 1) world_.reset();  // mpirun -n 1: alone after all (MPI stays initialised)
#endif
}

RunProcesses::~RunProcesses() {
#ifdef SPD_WITH_MPI
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
#endif
}

int RunProcesses::rank() const { return world_ ? world_->rank() : 0; }
int RunProcesses::size() const { return world_ ? world_->size() : 1; }
ProcessGroup* RunProcesses::group() { return world_.get(); }

void RunProcesses::abort_all(int status) {
#ifdef SPD_WITH_MPI
  if (world_) MPI_Abort(MPI_COMM_WORLD, status);
#else
  (void)status;
#endif
}

}  // namespace spd::cli
