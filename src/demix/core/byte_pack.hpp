#pragma once
// Values of trivially copyable types packed into bytes and read back in
// the same order: the messages between the processes of a run.
#include <cstring>
#include <type_traits>
#include <vector>

namespace demix {

template <class T>
void put(std::vector<char>& out, const T& x) {
  static_assert(std::is_trivially_copyable_v<T> || std::is_standard_layout_v<T>);
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, static_cast<const void*>(&x), sizeof(T));
}

template <class T>
T take(const char*& in) {
  T x;
  std::memcpy(static_cast<void*>(&x), in, sizeof(T));
  in += sizeof(T);
  return x;
}

}  // namespace demix
