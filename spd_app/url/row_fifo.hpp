#pragma once
// A FIFO of fixed-width float rows with a bounded capacity (a ring buffer): when full, a push
// drops the oldest row. Each row carries an int label (DIAYN's shared cache keeps the skill
// there; the per-skill caches leave it 0). Rows are indexed 0 = oldest .. size() - 1 = newest.
#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

namespace spd::url {

class RowFifo {
 public:
  RowFifo() = default;
  RowFifo(int width, int capacity);  // both >= 1

  void push(std::span<const float> row, int label = 0);
  void clear();
  int size() const { return size_; }
  int width() const { return width_; }
  int capacity() const { return capacity_; }
  std::span<const float> row(int i) const;  // 0 = oldest
  int label(int i) const;
  // Appends rows i0, i1, ... (in the given order) to out, row-major.
  void gather(std::span<const int> indices, std::vector<float>& out) const;

  // Binary: width, capacity, the rows oldest first. load() requires the same width and
  // capacity and throws std::runtime_error naming the problem otherwise.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  std::size_t slot(int i) const;
  int width_ = 0, capacity_ = 0, size_ = 0, head_ = 0;  // head_: slot of the oldest row
  std::vector<float> data_;
  std::vector<int> labels_;
};

}  // namespace spd::url
