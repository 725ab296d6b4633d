#pragma once
// Checkpoint sections: the project's binary codec (nn/binary_io.hpp) with u64 length prefixes
// for arrays and strings and a tag string at the start of each section. Readers throw
// std::runtime_error "checkpoint: ..." naming what was being read.
#include <cstdint>
#include <istream>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "envs/generator.hpp"
#include "nn/binary_io.hpp"

namespace spd::marl::bin {

inline nn::detail::BinaryReader reader(std::istream& in) { return nn::detail::BinaryReader(in, "checkpoint"); }

template <class T>
void write(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  nn::detail::BinaryWriter(out).number(v);
}

template <class T>
T read(std::istream& in, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>);
  return reader(in).number<T>(what);
}

template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  write<std::uint64_t>(out, v.size());
  nn::detail::BinaryWriter(out).bytes(v.data(), v.size() * sizeof(T));
}

template <class T>
std::vector<T> read_vector(std::istream& in, const char* what, std::uint64_t max_size = (1ull << 36)) {
  static_assert(std::is_trivially_copyable_v<T>);
  nn::detail::BinaryReader r = reader(in);
  const auto n = r.number<std::uint64_t>(what);
  if (n > max_size) r.fail(std::string("implausible size of ") + what);
  std::vector<T> v(static_cast<std::size_t>(n));
  r.bytes(reinterpret_cast<char*>(v.data()), v.size() * sizeof(T), what);
  return v;
}

// A record count that cannot exceed `max` (e.g. the bytes left over the smallest record), so a
// damaged count is an error naming it, not a huge allocation.
inline std::uint64_t read_count(std::istream& in, const char* what, std::uint64_t max) {
  nn::detail::BinaryReader r = reader(in);
  const auto n = r.number<std::uint64_t>(what);
  if (n > max) r.fail(std::string("implausible ") + what + " " + std::to_string(n) + " (at most " + std::to_string(max) + ")");
  return n;
}

inline void write_string(std::ostream& out, const std::string& s) {
  write<std::uint64_t>(out, s.size());
  nn::detail::BinaryWriter(out).bytes(s.data(), s.size());
}

inline std::string read_string(std::istream& in, const char* what) {
  nn::detail::BinaryReader r = reader(in);
  const auto n = r.number<std::uint64_t>(what);
  if (n > (1ull << 30)) r.fail(std::string("implausible size of ") + what);
  std::string s(static_cast<std::size_t>(n), '\0');
  r.bytes(s.data(), s.size(), what);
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
