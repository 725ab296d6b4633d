// Matrix Market input and output of sparse matrices (graphs), and correspondence files.
// Part of the graph API (gwot/graph.hpp includes it).
#pragma once

#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Reads a Matrix Market file (NIST format, "%%MatrixMarket matrix ..." banner).
/// Supported: formats coordinate and array; fields real, double, integer and pattern (pattern
/// entries read as 1); symmetries general, symmetric and skew-symmetric (the stored entries
/// are mirrored; an entry of either triangle stands for itself and its mirror). Duplicate
/// coordinate entries are summed. Comment lines (%) and blank lines are skipped.
/// Throws gwot::invalid_argument with a message naming the file, and the line where it
/// applies, for a file that cannot be opened, is not a Matrix Market file, has an unsupported
/// type (complex, hermitian, vector), bad sizes, an out-of-range index, a malformed or
/// non-finite value, or too few / too many entries.
template <class Scalar = double>
SparseMatrix<Scalar> read_matrix_market(const std::string& path);
/// The same from a stream (text in memory, a decompressing stream, ...); `name` stands for the
/// file in the messages.
template <class Scalar = double>
SparseMatrix<Scalar> read_matrix_market(std::istream& in, const std::string& name);

/// The field of a Matrix Market file (real, integer or pattern).
enum class MatrixMarketField { Real, Integer, Pattern };

/// Options of write_matrix_market.
struct MatrixMarketWriteOptions {
  /// Real: values written with enough digits to read back exactly; Integer: values must be
  /// integers; Pattern: only the positions of the stored entries.
  MatrixMarketField field = MatrixMarketField::Real;
  /// Write "symmetric" (the lower triangle only); the matrix must then be exactly symmetric.
  bool symmetric = false;
  /// Optional comment, written after the banner (one "%" line per line of text).
  std::string comment;
};

/// Writes A as a coordinate Matrix Market file (1-based indices, explicit zeros kept).
/// Throws gwot::invalid_argument when the file cannot be written, when symmetric is asked
/// for a non-symmetric matrix, or when field Integer is asked for non-integer values.
template <class Scalar>
void write_matrix_market(const std::string& path, const SparseMatrix<Scalar>& A,
                         const MatrixMarketWriteOptions& options = {});

/// Reads a correspondence / ground-truth file: one non-negative integer per line (blank
/// lines ignored), e.g. the yeast_noiseNN.truth files (line i: the node of the noisy graph
/// that node i of the clean graph became). Throws gwot::invalid_argument naming the file and
/// line on error.
std::vector<Index> read_index_file(const std::string& path);
/// The same from a stream; `name` stands for the file in the messages.
std::vector<Index> read_index_file(std::istream& in, const std::string& name);

/// "real", "integer", "pattern".
std::string_view to_string(MatrixMarketField f) noexcept;

}  // namespace gwot
