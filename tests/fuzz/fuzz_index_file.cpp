// Fuzz target: the correspondence / ground-truth reader (gwot::read_index_file, from a stream):
// non-negative integers, one per line, or gwot::invalid_argument.
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/graph_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    for (const gwot::Index v : gwot::read_index_file(in, "fuzz.truth"))
      gwot_fuzz::require(v >= 0, "read_index_file returned a negative index");
  } catch (const gwot::invalid_argument&) {
  }
  return 0;
}
