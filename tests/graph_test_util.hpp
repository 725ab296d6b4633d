// Helpers of the graph tests (test_graph_io.cpp, test_graph.cpp): a scratch directory, a dense
// copy of a sparse matrix, a permutation check.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gwot/types.hpp"

namespace gwot::testing {

/// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("gwot_test_graph_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name, const std::string& content) const {
    const std::string p = (path / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
};

inline Matrix<double> dense(const SparseMatrix<double>& A) { return Matrix<double>(A); }

inline bool is_permutation_of_range(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] != Index(i)) return false;
  return true;
}

}  // namespace gwot::testing
