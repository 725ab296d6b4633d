// Tests of gwot/graph_io.hpp: Matrix Market input / output (round trips, hand-written files of
// every supported kind, clear errors naming the file and line for bad files) and index files.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/graph.hpp"
#include "graph_test_util.hpp"
#include "test_util.hpp"

using gwot::Index;
using namespace gwot::testing;  // test_util.hpp, graph_test_util.hpp
using Sp = gwot::SparseMatrix<double>;
namespace fs = std::filesystem;

// --- Matrix Market --------------------------------------------------------------------------

TEST_CASE("matrix market: write / read round trip (real, symmetric, pattern, integer, float)") {
  TempDir dir;
  const Sp G = gwot::barabasi_albert_graph(60, 3, 7);
  Sp W = G;  // weighted copy with non-trivial values
  for (Index k = 0; k < W.outerSize(); ++k)
    for (Sp::InnerIterator it(W, k); it; ++it) it.valueRef() = 0.1 + 1.0 / double(1 + it.row() + it.col());

  const std::string general = (dir.path / "g.mtx").string();
  gwot::write_matrix_market(general, W);
  const Sp R = gwot::read_matrix_market(general);
  CHECK(R.rows() == 60);
  CHECK(R.nonZeros() == W.nonZeros());
  CHECK((dense(R) - dense(W)).cwiseAbs().maxCoeff() == 0.0);  // max_digits10: exact

  gwot::MatrixMarketWriteOptions so;
  so.symmetric = true;
  so.comment = "two\nlines";
  const std::string sym = (dir.path / "s.mtx").string();
  gwot::write_matrix_market(sym, W, so);
  {
    std::ifstream in(sym);
    std::string banner, c1, c2;
    std::getline(in, banner);
    std::getline(in, c1);
    std::getline(in, c2);
    CHECK(banner == "%%MatrixMarket matrix coordinate real symmetric");
    CHECK(c1 == "%two");
    CHECK(c2 == "%lines");
  }
  CHECK((dense(gwot::read_matrix_market(sym)) - dense(W)).cwiseAbs().maxCoeff() == 0.0);

  gwot::MatrixMarketWriteOptions po;
  po.field = gwot::MatrixMarketField::Pattern;
  const std::string pat = (dir.path / "p.mtx").string();
  gwot::write_matrix_market(pat, W, po);
  CHECK((dense(gwot::read_matrix_market(pat)) - dense(G)).cwiseAbs().maxCoeff() == 0.0);

  gwot::MatrixMarketWriteOptions io;
  io.field = gwot::MatrixMarketField::Integer;
  const std::string integer = (dir.path / "i.mtx").string();
  Sp I = 3.0 * G;
  gwot::write_matrix_market(integer, I, io);
  CHECK((dense(gwot::read_matrix_market(integer)) - dense(I)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(contains(message_of([&] { gwot::write_matrix_market(integer, W, io); }), "non-integer"));

  const gwot::SparseMatrix<float> F = W.cast<float>();
  const std::string fl = (dir.path / "f.mtx").string();
  gwot::write_matrix_market(fl, F);
  const auto RF = gwot::read_matrix_market<float>(fl);
  CHECK((gwot::Matrix<float>(RF) - gwot::Matrix<float>(F)).cwiseAbs().maxCoeff() == 0.0f);

  // Symmetric output of a non-symmetric matrix is refused.
  Sp U(3, 3);
  U.insert(0, 1) = 1.0;
  CHECK(contains(message_of([&] { gwot::write_matrix_market((dir.path / "u.mtx").string(), U, so); }),
                 "not symmetric"));
  // An unwritable path names the file.
  CHECK(contains(message_of([&] { gwot::write_matrix_market((dir.path / "no/such/dir.mtx").string(), W); }),
                 "cannot open for writing"));
}

TEST_CASE("matrix market: hand-written files of each supported kind") {
  TempDir dir;
  SUBCASE("pattern symmetric, comments and blank lines, entries of either triangle") {
    const auto p = dir.file("a.mtx",
                            "%%MatrixMarket matrix coordinate pattern symmetric\n"
                            "% a comment\n"
                            "\n"
                            "4 4 3\n"
                            "2 1\n"
                            "\n"
                            "3 3\n"
                            "2 4\n");
    const auto A = dense(gwot::read_matrix_market(p));
    gwot::Matrix<double> E = gwot::Matrix<double>::Zero(4, 4);
    E(1, 0) = E(0, 1) = 1;
    E(2, 2) = 1;
    E(1, 3) = E(3, 1) = 1;
    CHECK(A == E);
  }
  SUBCASE("integer general with duplicates summed, CRLF line ends, upper-case banner") {
    const auto p = dir.file("b.mtx",
                            "%%MatrixMarket MATRIX Coordinate INTEGER General\r\n"
                            "2 3 3\r\n"
                            "1 3 5\r\n"
                            "2 1 -2\r\n"
                            "1 3 4\r\n");
    const auto A = dense(gwot::read_matrix_market(p));
    REQUIRE(A.rows() == 2);
    REQUIRE(A.cols() == 3);
    CHECK(A(0, 2) == 9);
    CHECK(A(1, 0) == -2);
    CHECK(A.cwiseAbs().sum() == 11);
  }
  SUBCASE("real skew-symmetric") {
    const auto p = dir.file("c.mtx",
                            "%%MatrixMarket matrix coordinate real skew-symmetric\n"
                            "3 3 1\n"
                            "3 1 2.5e-1\n");
    const auto A = dense(gwot::read_matrix_market(p));
    CHECK(A(2, 0) == 0.25);
    CHECK(A(0, 2) == -0.25);
    CHECK(A.cwiseAbs().sum() == 0.5);
  }
  SUBCASE("array general (column-major) and array symmetric (lower triangle)") {
    const auto g = dir.file("d.mtx",
                            "%%MatrixMarket matrix array real general\n"
                            "2 2\n1\n2\n0\n4\n");
    const auto A = dense(gwot::read_matrix_market(g));
    CHECK(A(0, 0) == 1);
    CHECK(A(1, 0) == 2);
    CHECK(A(0, 1) == 0);
    CHECK(A(1, 1) == 4);
    const auto s = dir.file("e.mtx",
                            "%%MatrixMarket matrix array real symmetric\n"
                            "2 2\n1\n2\n3\n");
    const auto S = dense(gwot::read_matrix_market(s));
    CHECK(S(0, 1) == 2);
    CHECK(S(1, 0) == 2);
    CHECK(S(1, 1) == 3);
  }
  SUBCASE("empty matrix") {
    const auto p = dir.file("z.mtx", "%%MatrixMarket matrix coordinate real general\n0 0 0\n");
    const auto A = gwot::read_matrix_market(p);
    CHECK(A.rows() == 0);
    CHECK(A.nonZeros() == 0);
  }
}

TEST_CASE("matrix market: bad files give clear errors naming the file and line") {
  TempDir dir;
  const std::string hdr = "%%MatrixMarket matrix coordinate real general\n";
  auto err = [&](const std::string& name, const std::string& content) {
    const auto p = dir.file(name, content);
    const std::string m = message_of([&] { (void)gwot::read_matrix_market(p); });
    CHECK(contains(m, "read_matrix_market"));
    CHECK(contains(m, name));
    return m;
  };
  const std::string missing = (dir.path / "missing.mtx").string();
  const std::string m0 = message_of([&] { (void)gwot::read_matrix_market(missing); });
  CHECK(contains(m0, "missing.mtx"));
  CHECK(contains(m0, "cannot open"));

  CHECK(contains(err("empty.mtx", ""), "empty"));
  std::string m = err("nobanner.mtx", "3 3 1\n1 1 1\n");
  CHECK(contains(m, "line 1"));
  CHECK(contains(m, "not a Matrix Market file"));
  CHECK(contains(err("short.mtx", "%%MatrixMarket matrix coordinate real\n"), "malformed banner"));
  CHECK(contains(err("complex.mtx", "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n"),
                 "complex"));
  CHECK(contains(err("herm.mtx", "%%MatrixMarket matrix coordinate real hermitian\n1 1 0\n"), "hermitian"));
  CHECK(contains(err("vector.mtx", "%%MatrixMarket vector coordinate real general\n1 1 0\n"), "object"));
  CHECK(contains(err("format.mtx", "%%MatrixMarket matrix sparse real general\n1 1 0\n"), "format"));
  CHECK(contains(err("nosize.mtx", hdr + "% only comments\n"), "size line"));
  m = err("badsize.mtx", hdr + "3 x 1\n");
  CHECK(contains(m, "line 2"));
  CHECK(contains(m, "malformed size line"));
  CHECK(contains(err("negsize.mtx", hdr + "-3 3 1\n"), "negative size"));
  // A size line beyond memory is refused by its numbers (it used to end in std::bad_alloc).
  m = err("huge.mtx", hdr + "99999999999 99999999999 1\n1 1 1.0\n");
  CHECK(contains(m, "line 2"));
  CHECK(contains(m, "99999999999 x 99999999999 matrix is too large"));
  CHECK(contains(err("toomany.mtx", hdr + "2 2 5\n"), "5 entries declared"));
  CHECK(contains(err("symrect.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 3 0\n"), "square"));
  m = err("range.mtx", hdr + "3 3 2\n1 1 1\n4 1 1\n");
  CHECK(contains(m, "line 4"));
  CHECK(contains(m, "outside"));
  CHECK(contains(err("zeroidx.mtx", hdr + "3 3 1\n0 1 1\n"), "1-based"));
  m = err("value.mtx", hdr + "3 3 1\n1 1 abc\n");
  CHECK(contains(m, "line 3"));
  CHECK(contains(m, "malformed real value"));
  CHECK(contains(err("intval.mtx", "%%MatrixMarket matrix coordinate integer general\n3 3 1\n1 1 1.5\n"),
                 "malformed integer"));
  CHECK(contains(err("nan.mtx", hdr + "3 3 1\n1 1 nan\n"), "non-finite"));
  CHECK(contains(err("fields.mtx", hdr + "3 3 1\n1 1\n"), "malformed entry"));
  CHECK(contains(err("trunc.mtx", hdr + "3 3 3\n1 1 1\n2 2 1\n"), "truncated"));
  CHECK(contains(err("extra.mtx", hdr + "3 3 1\n1 1 1\n2 2 1\n"), "more entries"));
  CHECK(contains(err("skewdiag.mtx", "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n1 1 1\n"),
                 "diagonal"));
}

TEST_CASE("read_index_file") {
  TempDir dir;
  const auto p = dir.file("t.truth", "2\n0\n\n1\n");
  CHECK(gwot::read_index_file(p) == std::vector<Index>{2, 0, 1});
  CHECK(contains(message_of([&] { (void)gwot::read_index_file(dir.file("b.truth", "1\nx\n")); }), "line 2"));
  CHECK(contains(message_of([&] { (void)gwot::read_index_file(dir.file("n.truth", "-1\n")); }), "negative"));
  CHECK(contains(message_of([&] { (void)gwot::read_index_file((dir.path / "none").string()); }), "cannot open"));
}
