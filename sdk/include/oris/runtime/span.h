// Views the runtime's jobs read and write through: Span<T> (contiguous) and StridedSpan<T> (one
// element every byte_stride bytes, for positions and normals inside an engine's interleaved vertex
// buffer). Neither owns memory. C++17, standard library only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace oris::runtime {

// `size` consecutive T at `data`.
template <class T>
class Span {
 public:
  constexpr Span() = default;
  constexpr Span(T* data, size_t size) : data_(data), size_(size) {}
  template <class U, class = std::enable_if_t<std::is_convertible_v<U (*)[], T (*)[]>>>
  Span(std::vector<U>& v) : data_(v.data()), size_(v.size()) {}
  template <class U, class = std::enable_if_t<std::is_convertible_v<const U (*)[], T (*)[]>>>
  Span(const std::vector<U>& v) : data_(v.data()), size_(v.size()) {}
  template <class U, size_t N, class = std::enable_if_t<std::is_convertible_v<U (*)[], T (*)[]>>>
  constexpr Span(std::array<U, N>& a) : data_(a.data()), size_(N) {}
  template <class U, class = std::enable_if_t<std::is_convertible_v<U (*)[], T (*)[]>>>
  constexpr Span(Span<U> other) : data_(other.data()), size_(other.size()) {}

  constexpr T* data() const { return data_; }
  constexpr size_t size() const { return size_; }
  constexpr bool empty() const { return size_ == 0; }
  constexpr T& operator[](size_t i) const { return data_[i]; }
  constexpr T* begin() const { return data_; }
  constexpr T* end() const { return data_ + size_; }

 private:
  T* data_ = nullptr;
  size_t size_ = 0;
};

// `count` elements, element i starting `i * byte_stride` bytes after `data`; each element is
// `components` consecutive T (the jobs use 3: x y z). A tightly packed float3 array has byte_stride 12;
// a position at offset 0 of a 32-byte vertex has byte_stride 32.
template <class T>
class StridedSpan {
 public:
  using Byte = std::conditional_t<std::is_const_v<T>, const unsigned char, unsigned char>;

  constexpr StridedSpan() = default;
  StridedSpan(T* data, size_t count, size_t byte_stride) : data_(data), count_(count), byte_stride_(byte_stride) {}
  // A packed array of `components`-float elements (e.g. a #V x 3 std::vector<float>).
  static StridedSpan packed(Span<T> values, size_t components = 3) {
    return StridedSpan(values.data(), values.size() / components, components * sizeof(T));
  }
  template <class U, class = std::enable_if_t<std::is_convertible_v<U (*)[], T (*)[]>>>
  StridedSpan(StridedSpan<U> other) : data_(other.data()), count_(other.size()), byte_stride_(other.byte_stride()) {}

  T* data() const { return data_; }
  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  size_t byte_stride() const { return byte_stride_; }
  // The first component of element i.
  T* operator[](size_t i) const { return reinterpret_cast<T*>(reinterpret_cast<Byte*>(data_) + i * byte_stride_); }
  // True when elements of `components` T neither overlap nor misalign: a non-null, T-aligned base
  // and a stride that is a multiple of alignof(T) and at least components * sizeof(T).
  bool valid_for(size_t components) const {
    return data_ != nullptr && reinterpret_cast<std::uintptr_t>(data_) % alignof(T) == 0 &&
           byte_stride_ % alignof(T) == 0 && byte_stride_ >= components * sizeof(T);
  }
  bool is_packed(size_t components) const { return byte_stride_ == components * sizeof(T); }

 private:
  T* data_ = nullptr;
  size_t count_ = 0;
  size_t byte_stride_ = 0;
};

}  // namespace oris::runtime
