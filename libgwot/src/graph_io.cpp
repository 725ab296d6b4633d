// Matrix Market input / output and index files of gwot/graph_io.hpp.
//
// The reader is a small line-based parser of the NIST Matrix Market exchange format
// (R. F. Boisvert, R. Pozo, K. Remington, "The Matrix Market exchange formats: initial
// design", NISTIR 5935, 1996). It reads with std::from_chars, so it is locale-independent,
// and reports every problem as gwot::invalid_argument naming the file and the line.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "gwot/graph_io.hpp"
#include "validate.hpp"

namespace gwot {
namespace {

// This machine's physical memory in bytes, 0 where the system does not say.
double physical_memory_bytes() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return double(pages) * double(page);
#endif
  return 0.0;
}

[[noreturn]] void fail_file(const char* function, const std::string& path, const std::string& what) {
  detail::throw_invalid(function, "file '" + path + "': " + what);
}

[[noreturn]] void fail_line(const char* function, const std::string& path, long long line,
                            const std::string& what) {
  detail::throw_invalid(function, "file '" + path + "' line " + std::to_string(line) + ": " + what);
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

/// Splits on blanks (spaces, tabs, \r).
std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && !(s[j] == ' ' || s[j] == '\t' || s[j] == '\r')) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

bool blank(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

bool parse_int(std::string_view t, long long& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && ptr == t.data() + t.size();
}

bool parse_double(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && ptr == t.data() + t.size();
}

enum class Field { Real, Integer, Pattern };
enum class Sym { General, Symmetric, Skew };

}  // namespace

template <class Scalar>
SparseMatrix<Scalar> read_matrix_market(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_file("read_matrix_market", path, std::string("cannot open (") + std::strerror(errno) + ")");
  return read_matrix_market<Scalar>(in, path);
}

template <class Scalar>
SparseMatrix<Scalar> read_matrix_market(std::istream& in, const std::string& path) {
  constexpr const char* fn = "read_matrix_market";
  std::string line;
  long long lineno = 0;
  if (!std::getline(in, line)) fail_file(fn, path, "is empty, not a Matrix Market file");
  ++lineno;
  const auto head = tokens(line);
  if (head.empty() || lower(head[0]) != "%%matrixmarket")
    fail_line(fn, path, 1, "not a Matrix Market file (expected the banner '%%MatrixMarket matrix "
                           "coordinate real general' or similar)");
  if (head.size() != 5)
    fail_line(fn, path, 1, "malformed banner: expected '%%MatrixMarket matrix <format> <field> "
                           "<symmetry>'");
  const std::string object = lower(head[1]), format = lower(head[2]), field_s = lower(head[3]),
                    sym_s = lower(head[4]);
  if (object != "matrix")
    fail_line(fn, path, 1, "unsupported object '" + object + "' (only 'matrix' is supported)");
  if (format != "coordinate" && format != "array")
    fail_line(fn, path, 1, "unknown format '" + format + "' (expected 'coordinate' or 'array')");
  const bool coordinate = format == "coordinate";
  Field field;
  if (field_s == "real" || field_s == "double") field = Field::Real;
  else if (field_s == "integer") field = Field::Integer;
  else if (field_s == "pattern") field = Field::Pattern;
  else if (field_s == "complex")
    fail_line(fn, path, 1, "unsupported field 'complex' (only real, integer and pattern matrices "
                           "can be read)");
  else
    fail_line(fn, path, 1, "unknown field '" + field_s + "'");
  if (field == Field::Pattern && !coordinate)
    fail_line(fn, path, 1, "field 'pattern' is only valid with format 'coordinate'");
  Sym sym;
  if (sym_s == "general") sym = Sym::General;
  else if (sym_s == "symmetric") sym = Sym::Symmetric;
  else if (sym_s == "skew-symmetric") sym = Sym::Skew;
  else if (sym_s == "hermitian")
    fail_line(fn, path, 1, "unsupported symmetry 'hermitian' (complex matrices are not supported)");
  else
    fail_line(fn, path, 1, "unknown symmetry '" + sym_s + "'");
  if (sym == Sym::Skew && field == Field::Pattern)
    fail_line(fn, path, 1, "symmetry 'skew-symmetric' is not valid with field 'pattern'");

  // Size line (after comments and blank lines).
  std::vector<std::string_view> tk;
  bool have_size = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank(line) || line[0] == '%') continue;
    tk = tokens(line);
    have_size = true;
    break;
  }
  if (!have_size) fail_file(fn, path, "ends before the size line");
  const std::size_t want = coordinate ? 3 : 2;
  long long rows = 0, cols = 0, nnz = 0;
  if (tk.size() != want || !parse_int(tk[0], rows) || !parse_int(tk[1], cols) ||
      (coordinate && !parse_int(tk[2], nnz)))
    fail_line(fn, path, lineno,
              std::string("malformed size line (expected ") +
                  (coordinate ? "'rows cols entries'" : "'rows cols'") + " as integers)");
  if (rows < 0 || cols < 0 || nnz < 0) fail_line(fn, path, lineno, "negative size");
  if (sym != Sym::General && rows != cols)
    fail_line(fn, path, lineno,
              "a " + sym_s + " matrix must be square, but the size line says " +
                  std::to_string(rows) + " x " + std::to_string(cols));
  // The compressed matrix holds rows + 1 offsets whatever the entries, so a size line beyond
  // what fits in memory must be refused here, by its numbers, not by std::bad_alloc later.
  constexpr long long kMaxDimension = (1LL << 31) - 1;
  if (rows > kMaxDimension || cols > kMaxDimension)
    fail_line(fn, path, lineno,
              "a " + std::to_string(rows) + " x " + std::to_string(cols) +
                  " matrix is too large (at most " + std::to_string(kMaxDimension) + " rows and columns)");
  // Building the compressed matrix takes a row-offset and a column-count array (twice, with the
  // transposed temporary of setFromTriplets) whatever the entries; over half the machine's
  // memory for those would leave no room for the solvers, and a zero-filled allocation that size
  // can end in the OOM killer rather than in std::bad_alloc.
  if (const double need = 2.0 * double(rows + cols + 2) * sizeof(Index), have = physical_memory_bytes();
      have > 0 && need > have / 2)
    fail_line(fn, path, lineno,
              "a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix needs " +
                  std::to_string(static_cast<long long>(need / 1e9)) +
                  " GB for its offsets alone, more than half of this machine's " +
                  std::to_string(static_cast<long long>(have / 1e9)) + " GB of memory");
  const double cells = double(rows) * double(cols);
  if (coordinate && double(nnz) > cells)
    fail_line(fn, path, lineno,
              std::to_string(nnz) + " entries declared for a " + std::to_string(rows) + " x " +
                  std::to_string(cols) + " matrix");
  if (!coordinate && cells > 1e9)
    fail_line(fn, path, lineno, "dense array of " + std::to_string(rows) + " x " +
                                    std::to_string(cols) + " entries is too large to read");

  // Number of values to read.
  long long expected = nnz;
  if (!coordinate) {
    if (sym == Sym::General) expected = rows * cols;
    else if (sym == Sym::Symmetric) expected = rows * (rows + 1) / 2;
    else expected = rows * (rows - 1) / 2;
  }

  // Reserve for what the size line declares, but not beyond 2^20 entries: a short file that
  // declares 10^8 entries must not cost gigabytes before its first entry is read; a large one
  // grows the vector geometrically from there.
  std::vector<Eigen::Triplet<Scalar, Index>> trip;
  trip.reserve(static_cast<std::size_t>(std::min<long long>(expected, 1LL << 20)) *
               (sym == Sym::General ? 1 : 2));
  auto add = [&](long long i, long long j, double v) {  // 0-based
    trip.emplace_back(Index(i), Index(j), Scalar(v));
    if (sym != Sym::General && i != j)
      trip.emplace_back(Index(j), Index(i), Scalar(sym == Sym::Skew ? -v : v));
  };

  // The value token of a coordinate or array entry: an integer file holds integers only.
  auto value_of = [&](std::string_view token) {
    double v = 0.0;
    if (field == Field::Integer) {
      long long iv = 0;
      if (!parse_int(token, iv))
        fail_line(fn, path, lineno, "malformed integer value '" + std::string(token) + "'");
      v = double(iv);
    } else if (!parse_double(token, v)) {
      fail_line(fn, path, lineno, "malformed real value '" + std::string(token) + "'");
    }
    if (!std::isfinite(v)) fail_line(fn, path, lineno, "non-finite value '" + std::string(token) + "'");
    return v;
  };

  long long count = 0;
  long long arr_i = 0, arr_j = 0;  // array format: column-major position
  if (!coordinate && sym == Sym::Skew) arr_i = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank(line) || line[0] == '%') continue;
    if (count == expected)
      fail_line(fn, path, lineno,
                "more entries than the " + std::to_string(expected) + " the size line declares");
    tk = tokens(line);
    double v = 1.0;
    if (coordinate) {
      const std::size_t nt = field == Field::Pattern ? 2 : 3;
      if (tk.size() != nt)
        fail_line(fn, path, lineno,
                  std::string("malformed entry (expected ") +
                      (field == Field::Pattern ? "'row col'" : "'row col value'") + ")");
      long long i = 0, j = 0;
      if (!parse_int(tk[0], i) || !parse_int(tk[1], j))
        fail_line(fn, path, lineno, "malformed index (expected integers)");
      if (i < 1 || i > rows || j < 1 || j > cols)
        fail_line(fn, path, lineno,
                  "index (" + std::to_string(i) + ", " + std::to_string(j) + ") outside the " +
                      std::to_string(rows) + " x " + std::to_string(cols) + " matrix (indices are 1-based)");
      if (field != Field::Pattern) v = value_of(tk[2]);
      if (sym == Sym::Skew && i == j)
        fail_line(fn, path, lineno, "diagonal entry in a skew-symmetric matrix");
      add(i - 1, j - 1, v);
    } else {
      if (tk.size() != 1) fail_line(fn, path, lineno, "malformed array entry (expected one value)");
      v = value_of(tk[0]);
      if (v != 0.0) add(arr_i, arr_j, v);
      // Next position, column-major; symmetric: lower triangle (i >= j), skew: i > j.
      ++arr_i;
      if (arr_i >= rows) {
        ++arr_j;
        arr_i = sym == Sym::General ? 0 : (sym == Sym::Symmetric ? arr_j : arr_j + 1);
      }
    }
    ++count;
  }
  if (in.bad()) fail_file(fn, path, "read error");
  if (count < expected)
    fail_file(fn, path,
              "has " + std::to_string(count) + " entries but the size line declares " +
                  std::to_string(expected) + " (truncated file?)");

  try {
    SparseMatrix<Scalar> A{Index(rows), Index(cols)};
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    return A;
  } catch (const std::bad_alloc&) {
    fail_file(fn, path,
              "not enough memory for the " + std::to_string(rows) + " x " + std::to_string(cols) +
                  " matrix its size line declares");
  }
}

template <class Scalar>
void write_matrix_market(const std::string& path, const SparseMatrix<Scalar>& A,
                         const MatrixMarketWriteOptions& options) {
  constexpr const char* fn = "write_matrix_market";
  if (options.symmetric) {
    if (A.rows() != A.cols())
      detail::throw_invalid_arg(fn, "A", "is not square (" + std::to_string(A.rows()) + " x " +
                                             std::to_string(A.cols()) + ") but symmetric output was asked");
    const SparseMatrix<Scalar> At = A.transpose();
    const SparseMatrix<Scalar> D = A - At;
    for (Index k = 0; k < D.outerSize(); ++k)
      for (typename SparseMatrix<Scalar>::InnerIterator it(D, k); it; ++it)
        if (it.value() != Scalar(0))
          detail::throw_invalid_arg(fn, "A", "is not symmetric (entry " +
                                                 detail::describe_index(it.row(), it.col()) +
                                                 " differs from its mirror) but symmetric output was asked");
  }
  Index count = 0;
  for (Index k = 0; k < A.outerSize(); ++k)
    for (typename SparseMatrix<Scalar>::InnerIterator it(A, k); it; ++it) {
      const double v = double(it.value());
      if (!std::isfinite(v))
        detail::throw_invalid_arg(fn, "A", "has a non-finite entry at " + detail::describe_index(it.row(), it.col()));
      if (options.field == MatrixMarketField::Integer && v != std::round(v))
        detail::throw_invalid_arg(fn, "A", "has a non-integer entry at " +
                                               detail::describe_index(it.row(), it.col()) +
                                               " but field Integer was asked");
      if (!options.symmetric || it.row() >= it.col()) ++count;
    }

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail_file(fn, path, std::string("cannot open for writing (") + std::strerror(errno) + ")");
  const char* field = options.field == MatrixMarketField::Real      ? "real"
                      : options.field == MatrixMarketField::Integer ? "integer"
                                                                    : "pattern";
  out << "%%MatrixMarket matrix coordinate " << field << ' '
      << (options.symmetric ? "symmetric" : "general") << '\n';
  if (!options.comment.empty()) {
    std::istringstream cs(options.comment);
    std::string cl;
    while (std::getline(cs, cl)) out << '%' << cl << '\n';
  }
  out << A.rows() << ' ' << A.cols() << ' ' << count << '\n';
  char buf[64];
  const int digits = std::numeric_limits<Scalar>::max_digits10;
  for (Index k = 0; k < A.outerSize(); ++k)
    for (typename SparseMatrix<Scalar>::InnerIterator it(A, k); it; ++it) {
      if (options.symmetric && it.row() < it.col()) continue;
      out << (it.row() + 1) << ' ' << (it.col() + 1);
      if (options.field == MatrixMarketField::Real) {
        std::snprintf(buf, sizeof buf, " %.*g", digits, double(it.value()));
        out << buf;
      } else if (options.field == MatrixMarketField::Integer) {
        std::snprintf(buf, sizeof buf, " %.0f", double(it.value()));
        out << buf;
      }
      out << '\n';
    }
  out.flush();
  if (!out) fail_file(fn, path, "write error");
}

std::vector<Index> read_index_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_file("read_index_file", path, std::string("cannot open (") + std::strerror(errno) + ")");
  return read_index_file(in, path);
}

std::vector<Index> read_index_file(std::istream& in, const std::string& path) {
  constexpr const char* fn = "read_index_file";
  std::vector<Index> out;
  std::string line;
  long long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (blank(line)) continue;
    const auto tk = tokens(line);
    long long v = 0;
    if (tk.size() != 1 || !parse_int(tk[0], v))
      fail_line(fn, path, lineno, "expected one integer per line");
    if (v < 0) fail_line(fn, path, lineno, "negative index " + std::to_string(v));
    out.push_back(Index(v));
  }
  if (in.bad()) fail_file(fn, path, "read error");
  return out;
}

template SparseMatrix<double> read_matrix_market<double>(const std::string&);
template SparseMatrix<float> read_matrix_market<float>(const std::string&);
template SparseMatrix<double> read_matrix_market<double>(std::istream&, const std::string&);
template SparseMatrix<float> read_matrix_market<float>(std::istream&, const std::string&);
template void write_matrix_market<double>(const std::string&, const SparseMatrix<double>&,
                                          const MatrixMarketWriteOptions&);
template void write_matrix_market<float>(const std::string&, const SparseMatrix<float>&,
                                         const MatrixMarketWriteOptions&);

}  // namespace gwot
