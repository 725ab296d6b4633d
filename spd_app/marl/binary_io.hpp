#pragma once
// Little binary readers and writers for checkpoints: fixed-width scalars and float arrays with a
// length prefix. Readers throw std::runtime_error on a short stream, naming what was being read.
#include <cstdint>
#include <istream>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "envs/generator.hpp"

namespace spd::marl::bin {

template <class T>
void write(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
T read(std::istream& in, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>);
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T)))
    throw std::runtime_error(std::string("checkpoint truncated while reading ") + what);
  return v;
}

template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write<std::uint64_t>(out, v.size());
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

template <class T>
std::vector<T> read_vector(std::istream& in, const char* what, std::uint64_t max_size = (1ull << 36)) {
  const auto n = read<std::uint64_t>(in, what);
  if (n > max_size) throw std::runtime_error(std::string("checkpoint corrupt: implausible size of ") + what);
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0 && !in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))))
    throw std::runtime_error(std::string("checkpoint truncated while reading ") + what);
  return v;
}

inline void write_string(std::ostream& out, const std::string& s) {
  write<std::uint64_t>(out, s.size());
  out.write(s.data(), std::streamsize(s.size()));
}

inline std::string read_string(std::istream& in, const char* what) {
  const auto n = read<std::uint64_t>(in, what);
  if (n > (1ull << 30)) throw std::runtime_error(std::string("checkpoint corrupt: implausible size of ") + what);
  std::string s(static_cast<std::size_t>(n), '\0');
  if (n > 0 && !in.read(s.data(), std::streamsize(n)))
    throw std::runtime_error(std::string("checkpoint truncated while reading ") + what);
  return s;
}

// A tag at the start of each section catches files of the wrong kind or version early.
inline void write_tag(std::ostream& out, const std::string& tag) { write_string(out, tag); }
inline void expect_tag(std::istream& in, const std::string& tag) {
  const std::string got = read_string(in, tag.c_str());
  if (got != tag) throw std::runtime_error("checkpoint: expected section '" + tag + "', found '" + got + "'");
}

// A generator's state as text (the standard's stream format) and back; a corrupt text throws.
// A generator's state in checkpoints: the environments' codec (envs/generator.hpp), with a
// damaged state reported as a corrupt checkpoint.
inline std::string rng_text(const std::mt19937_64& g) { return envs::generator_text(g); }
inline void set_rng(std::mt19937_64& g, const std::string& text) {
  try {
    g = envs::parse_generator_text(text, "checkpoint");
  } catch (const std::invalid_argument&) {
    throw std::runtime_error("checkpoint: corrupt random generator state");
  }
}

}  // namespace spd::marl::bin
