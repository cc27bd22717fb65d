#include "vela/hierarchy.h"

#include <algorithm>
#include <cassert>

namespace vela {

template <class T>
void local_to_object(std::span<const int32_t> parents, std::span<const TransformT<T>> local,
                     std::span<TransformT<T>> object, size_t first, size_t count) {
  assert(local.size() == parents.size() && object.size() == parents.size());
  const size_t end = first + std::min(count, parents.size() - std::min(first, parents.size()));
  for (size_t i = first; i < end; ++i) {
    const int32_t parent = parents[i];
    // Parents come before children, so object[parent] is already final here.
    object[i] = parent < 0 ? local[i] : object[size_t(parent)] * local[i];
  }
}

template void local_to_object<float>(std::span<const int32_t>, std::span<const Transformf>,
                                     std::span<Transformf>, size_t, size_t);
template void local_to_object<double>(std::span<const int32_t>, std::span<const Transformd>,
                                      std::span<Transformd>, size_t, size_t);

}  // namespace vela
