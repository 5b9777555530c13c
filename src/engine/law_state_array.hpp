#pragma once
// The law histories of many contacts (particle pairs, or the particles at one wall), stored as
// fixed-size slots of doubles, one after the other: the slot is as large as the largest State
// among the laws in use (contact::state_words), so a Hertz-Mindlin bed moves 24 bytes per contact
// instead of a 72-byte variant. The law of a slot comes from the materials of its contact, not
// from a tag; all-zero words are a fresh history of every law.
#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_model.hpp"
#include "engine/buffer_growth.hpp"

namespace tamp::engine {

class LawStateArray {
public:
  LawStateArray() = default; // wide enough for any law

  explicit LawStateArray(std::size_t words) : words_(words) {}

  std::size_t words() const noexcept { return words_; }
  // Sets the slots' width to the laws' (before any slot exists).
  void set_words(std::size_t words) noexcept {
    assert(data_.empty());
    words_ = words;
  }

  std::size_t size() const noexcept { return data_.size() / words_; }
  double* operator[](std::size_t k) noexcept { return data_.data() + k * words_; }
  const double* operator[](std::size_t k) const noexcept { return data_.data() + k * words_; }

  // n fresh slots.
  void assign(std::size_t n) {
    reserve_with_headroom(data_, n * words_);
    data_.assign(n * words_, 0.0);
  }
  // Contact k's history is deleted: a fresh slot.
  void clear(std::size_t k) noexcept {
    std::fill_n(data_.begin() + static_cast<std::ptrdiff_t>(k * words_), words_, 0.0);
  }
  // Slot k takes slot `from` of `other` (of the same width).
  void copy_from(std::size_t k, const LawStateArray& other, std::size_t from) noexcept {
    std::copy_n(other[from], words_, (*this)[k]);
  }
  void swap(LawStateArray& other) noexcept {
    std::swap(words_, other.words_);
    data_.swap(other.data_);
  }

  // The raw words, for checkpoints.
  const std::vector<double>& raw() const noexcept { return data_; }
  std::vector<double>& raw() noexcept { return data_; }

private:
  std::size_t words_ = contact::kMaxStateWords;
  std::vector<double> data_;
};

} // namespace tamp::engine
