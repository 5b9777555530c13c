#pragma once
// The buffers of the contact lists are refilled at every neighbour-list build, and the lists grow
// by a few contacts at a time as a bed is pressed. A buffer that must grow therefore takes a
// quarter more than it needs: otherwise it would move at each build and leave a freed block of
// its old size behind, and the heap (and the peak memory) would fill with such blocks.
#include <cstddef>
#include <vector>

namespace tamp::engine {

template <class T> void reserve_with_headroom(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4);
}

} // namespace tamp::engine
