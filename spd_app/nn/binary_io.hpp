#pragma once
// The project's one binary codec: raw little-endian numbers and bytes, reads that throw
// std::runtime_error naming what was being read. Parameter files and optimiser states use it
// with an 8-byte magic, a u32 version, u32-length names and float32 data; checkpoint sections
// (marl/binary_io.hpp) with u64 lengths and a tag string per section.
#include <bit>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nn/tensor.hpp"

namespace spd::nn::detail {

static_assert(std::endian::native == std::endian::little,
              "the parameter format stores raw little-endian numbers");

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  void magic(const char (&m)[9]) { out_.write(m, 8); }
  // The start of every file of the format: its magic and version.
  void header(const char (&m)[9], std::uint32_t version) {
    magic(m);
    number(version);
  }
  template <class T>
  void number(T v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void string(const std::string& s) {
    number<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void shape(const Matrix& m) {
    number<std::uint64_t>(static_cast<std::uint64_t>(m.rows()));
    number<std::uint64_t>(static_cast<std::uint64_t>(m.cols()));
  }
  void data(const Matrix& m) { bytes(m.data(), sizeof(float) * static_cast<std::size_t>(m.size())); }
  void bytes(const void* src, std::size_t n) {
    out_.write(static_cast<const char*>(src), static_cast<std::streamsize>(n));
  }
  // Throws when the stream failed (full disk, closed file).
  void finish(const std::string& what) {
    out_.flush();
    if (!out_) throw std::runtime_error(what + ": writing the stream failed");
  }

 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  BinaryReader(std::istream& in, std::string what) : in_(in), what_(std::move(what)) {}
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(what_ + ": " + message);
  }
  void magic(const char (&m)[9], const char* kind) {
    char got[8];
    bytes(got, 8, "the header");
    if (std::string(got, 8) != std::string(m, 8)) fail(std::string("not ") + kind + " (bad magic)");
  }
  // Checks what BinaryWriter::header wrote; `kind` names the file in messages ("an Adam state").
  void header(const char (&m)[9], const char* kind, std::uint32_t version) {
    magic(m, kind);
    const auto got = number<std::uint32_t>("the version");
    if (got != version) fail("unsupported version " + std::to_string(got));
  }
  template <class T>
  T number(const std::string& context) {
    T v{};
    bytes(reinterpret_cast<char*>(&v), sizeof v, context);
    return v;
  }
  std::string string(const std::string& context) {
    const auto n = number<std::uint32_t>(context);
    if (n > (1u << 16)) fail("implausible name length " + std::to_string(n) + " at " + context);
    std::string s(n, '\0');
    bytes(s.data(), n, context);
    return s;
  }
  // Reads a shape and checks it against the expected one before any data is read, so a
  // corrupt size never turns into a huge allocation.
  void shape(const Matrix& expected, const std::string& name) {
    const auto rows = number<std::uint64_t>("the shape of '" + name + "'");
    const auto cols = number<std::uint64_t>("the shape of '" + name + "'");
    if (rows != static_cast<std::uint64_t>(expected.rows()) ||
        cols != static_cast<std::uint64_t>(expected.cols()))
      fail("'" + name + "' is " + std::to_string(rows) + "x" + std::to_string(cols) +
           " in the stream but " + std::to_string(expected.rows()) + "x" +
           std::to_string(expected.cols()) + " here");
  }
  void data(Matrix& m, const std::string& context) {
    bytes(reinterpret_cast<char*>(m.data()), sizeof(float) * static_cast<std::size_t>(m.size()),
          context);
  }
  void bytes(char* dst, std::size_t n, const std::string& context) {
    in_.read(dst, static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) fail("truncated stream while reading " + context);
  }

 private:
  std::istream& in_;
  std::string what_;
};

// How read_parameter_table's messages name what is read ("stream", "state"), what it is read
// into ("model", "optimiser") and the arrays ("the values of", "the state of").
struct TableWords {
  const char* stream;
  const char* owner;
  const char* arrays;
};

// The table parameter files and optimiser states share: a u64 count, then per parameter its
// name, its shape and `arrays` float32 arrays of that shape (written in that order). Returns
// out[a][i], array a of parameter i, after checking every count, name and shape against `params`,
// so that a failed read leaves the caller's model or optimiser as it was.
inline std::vector<std::vector<Matrix>> read_parameter_table(BinaryReader& r,
                                                             const ParameterList& params,
                                                             std::size_t arrays,
                                                             const TableWords& words) {
  const auto count = r.number<std::uint64_t>("the parameter count");
  if (count != params.size())
    r.fail(std::string("the ") + words.stream + " holds " + std::to_string(count) +
           " parameters, the " + words.owner + " has " + std::to_string(params.size()));
  std::vector<std::vector<Matrix>> out(arrays, std::vector<Matrix>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Parameter& p = *params[i];
    const std::string name = r.string("the name of parameter " + std::to_string(i));
    if (name != p.name)
      r.fail("parameter " + std::to_string(i) + " is '" + name + "' in the " + words.stream +
             " but '" + p.name + "' in the " + words.owner);
    r.shape(p.value, name);
    for (std::vector<Matrix>& a : out) {
      a[i].resize(p.value.rows(), p.value.cols());
      r.data(a[i], std::string(words.arrays) + " '" + name + "'");
    }
  }
  return out;
}

}  // namespace spd::nn::detail
