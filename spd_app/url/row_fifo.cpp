#include "url/row_fifo.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

RowFifo::RowFifo(int width, int capacity) : width_(width), capacity_(capacity) {
  if (width < 1 || capacity < 1)
    throw std::invalid_argument("RowFifo: width and capacity must be >= 1 (got " + std::to_string(width) + ", " +
                                std::to_string(capacity) + ")");
  // Allocated in full up front: the caches fill within the first few thousand steps anyway.
  data_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(capacity), 0.0f);
  labels_.assign(static_cast<std::size_t>(capacity), 0);
}

std::size_t RowFifo::slot(int i) const { return static_cast<std::size_t>((head_ + i) % capacity_); }

void RowFifo::push(std::span<const float> row, int label) {
  if (static_cast<int>(row.size()) != width_)
    throw std::invalid_argument("RowFifo::push: row of " + std::to_string(row.size()) + " floats, expected " +
                                std::to_string(width_));
  std::size_t s;
  if (size_ < capacity_) {
    s = slot(size_);
    ++size_;
  } else {
    s = static_cast<std::size_t>(head_);
    head_ = (head_ + 1) % capacity_;
  }
  std::copy(row.begin(), row.end(), data_.begin() + static_cast<std::ptrdiff_t>(s * static_cast<std::size_t>(width_)));
  labels_[s] = label;
}

void RowFifo::clear() { size_ = head_ = 0; }

std::span<const float> RowFifo::row(int i) const {
  if (i < 0 || i >= size_)
    throw std::out_of_range("RowFifo::row: index " + std::to_string(i) + " of " + std::to_string(size_));
  return {data_.data() + slot(i) * static_cast<std::size_t>(width_), static_cast<std::size_t>(width_)};
}

int RowFifo::label(int i) const {
  if (i < 0 || i >= size_)
    throw std::out_of_range("RowFifo::label: index " + std::to_string(i) + " of " + std::to_string(size_));
  return labels_[slot(i)];
}

void RowFifo::gather(std::span<const int> indices, std::vector<float>& out) const {
  out.reserve(out.size() + indices.size() * static_cast<std::size_t>(width_));
  for (const int i : indices) {
    const auto r = row(i);
    out.insert(out.end(), r.begin(), r.end());
  }
}

void RowFifo::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.row_fifo.v1");
  bin::write<std::int32_t>(out, width_);
  bin::write<std::int32_t>(out, capacity_);
  bin::write<std::int32_t>(out, size_);
  for (int i = 0; i < size_; ++i) {
    const auto r = row(i);
    out.write(reinterpret_cast<const char*>(r.data()), static_cast<std::streamsize>(r.size() * sizeof(float)));
    bin::write<std::int32_t>(out, label(i));
  }
  if (!out) throw std::runtime_error("RowFifo::save: writing the stream failed");
}

void RowFifo::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.row_fifo.v1");
  const auto w = bin::read<std::int32_t>(in, "the cache's row width");
  const auto c = bin::read<std::int32_t>(in, "the cache's capacity");
  const auto n = bin::read<std::int32_t>(in, "the cache's size");
  if (w != width_ || c != capacity_)
    throw std::runtime_error("cache checkpoint: rows of " + std::to_string(w) + " floats, capacity " +
                             std::to_string(c) + " in the stream but " + std::to_string(width_) + ", " +
                             std::to_string(capacity_) + " here");
  if (n < 0 || n > c) throw std::runtime_error("cache checkpoint corrupt: size " + std::to_string(n));
  // Read into fresh storage so that a truncated stream leaves this cache as it was.
  std::vector<float> data(data_.size(), 0.0f);
  std::vector<int> labels(labels_.size(), 0);
  for (int i = 0; i < n; ++i) {
    float* dst = data.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(w);
    if (!in.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(static_cast<std::size_t>(w) * sizeof(float))))
      throw std::runtime_error("cache checkpoint truncated while reading row " + std::to_string(i));
    labels[static_cast<std::size_t>(i)] = bin::read<std::int32_t>(in, "a row label");
  }
  data_ = std::move(data);
  labels_ = std::move(labels);
  size_ = n;
  head_ = 0;
}

}  // namespace spd::url
