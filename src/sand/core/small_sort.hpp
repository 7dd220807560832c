#pragma once
/// \file small_sort.hpp
/// The sort of the short lists that hot loops make once per item (a monomer's candidate
/// neighbours, a disc's arcs): an insertion sort, which beats std::sort on a handful of
/// elements or on a list already nearly in order, and std::sort above `insertion_max`, so that
/// a crowded case has no quadratic worst case. Equal elements keep their order below the limit.
#include <algorithm>
#include <cstddef>

namespace sand {

template <class T, class Less>
void small_sort(T* first, std::size_t m, Less less, std::size_t insertion_max = 32) {
  if (m > insertion_max) {
    std::sort(first, first + m, less);
    return;
  }
  for (std::size_t k = 1; k < m; ++k) {
    const T x = first[k];
    std::size_t j = k;
    for (; j > 0 && less(x, first[j - 1]); --j) first[j] = first[j - 1];
    first[j] = x;
  }
}

}  // namespace sand
