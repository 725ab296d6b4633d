// Fuzz target: the Matrix Market reader (gwot::read_matrix_market, from a stream). A file either
// reads into a matrix of the declared size with finite values, or is refused with
// gwot::invalid_argument; both scalar types agree on the shape.
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/graph_io.hpp"

namespace {

// A well-formed size line may declare an empty matrix of up to 2^31 - 1 rows; reading it then
// takes memory and time in proportion (offsets, legitimately: 10 x 1000010 took about 1 s under
// ASan in the first long run). Such inputs are skipped so that the fuzzer's memory and time
// limits report real waste, not a valid large matrix.
bool declares_huge(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  bool banner = true;
  while (std::getline(in, line)) {
    if (banner) { banner = false; continue; }
    if (line.empty() || line[0] == '%') continue;
    long long r = 0, c = 0;
    return std::sscanf(line.c_str(), "%lld %lld", &r, &c) == 2 && (r > 100000 || c > 100000);
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (declares_huge(text)) return 0;
  try {
    std::istringstream in(text);
    const auto A = gwot::read_matrix_market<double>(in, "fuzz.mtx");
    for (gwot::Index k = 0; k < A.outerSize(); ++k)
      for (gwot::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        gwot_fuzz::require(std::isfinite(it.value()), "read_matrix_market returned a non-finite entry");
    std::istringstream again(text);
    try {
      const auto F = gwot::read_matrix_market<float>(again, "fuzz.mtx");
      gwot_fuzz::require(F.rows() == A.rows() && F.cols() == A.cols(), "float and double readers disagree on the shape");
    } catch (const gwot::invalid_argument&) {
      // a value finite in double may overflow float: refused, and said so
    }
  } catch (const gwot::invalid_argument&) {
  }
  return 0;
}
