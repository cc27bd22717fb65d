// vela/hierarchy.h — local-to-object composition (parents before children).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "vela/math.h"

namespace vela {

// object[i] = object[parent[i]] * local[i] (local[i] for roots), for i in
// [first, first + count). Joints before `first` must already hold object
// transforms in `object`. Spans must all have the skeleton's joint count.
template <class T>
void local_to_object(std::span<const int32_t> parents, std::span<const TransformT<T>> local,
                     std::span<TransformT<T>> object, size_t first = 0, size_t count = SIZE_MAX);

extern template void local_to_object<float>(std::span<const int32_t>, std::span<const Transformf>,
                                            std::span<Transformf>, size_t, size_t);
extern template void local_to_object<double>(std::span<const int32_t>, std::span<const Transformd>,
                                             std::span<Transformd>, size_t, size_t);

}  // namespace vela
