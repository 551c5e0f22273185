// A small vector for trivially copyable values: the first N elements live
// inline, so building a node's argument list usually allocates nothing.
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace bipedgen::symbolic::detail {

template <typename T, std::size_t N>
class SmallVec {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  SmallVec() = default;
  SmallVec(const SmallVec&) = delete;
  SmallVec& operator=(const SmallVec&) = delete;
  ~SmallVec() {
    if (data_ != Inline()) ::operator delete(data_);
  }

  void push_back(const T& value) {
    if (size_ == capacity_) Grow(2 * capacity_);
    ::new (static_cast<void*>(data_ + size_)) T(value);
    ++size_;
  }
  void append(std::span<const T> values) {
    if (values.empty()) return;
    reserve(size_ + values.size());
    std::memcpy(static_cast<void*>(data_ + size_), static_cast<const void*>(values.data()), values.size() * sizeof(T));
    size_ += values.size();
  }
  void reserve(std::size_t n) {
    if (n > capacity_) Grow(n);
  }
  void clear() { size_ = 0; }
  void pop_back() { --size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  T* data() { return data_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T& back() { return data_[size_ - 1]; }
  std::span<const T> span() const { return {data_, size_}; }

 private:
  T* Inline() { return std::launder(reinterpret_cast<T*>(buffer_)); }
  void Grow(std::size_t capacity) {
    T* data = static_cast<T*>(::operator new(capacity * sizeof(T)));
    std::memcpy(static_cast<void*>(data), static_cast<const void*>(data_), size_ * sizeof(T));
    if (data_ != Inline()) ::operator delete(data_);
    data_ = data;
    capacity_ = capacity;
  }

  alignas(T) std::byte buffer_[N * sizeof(T)];
  T* data_ = Inline();
  std::size_t size_ = 0;
  std::size_t capacity_ = N;
};

}  // namespace bipedgen::symbolic::detail
