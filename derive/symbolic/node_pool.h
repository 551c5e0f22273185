// Internal to derive/symbolic: the nodes of one Graph. A hash-consing table
// (open addressing), the index by id, and the bump arena the nodes live in.
// Intern is here, inline, because every expression built goes through it.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <span>
#include <string_view>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/expr_internal.h>

namespace bipedgen::symbolic::detail {

// What follows a node's header: the arguments of an operation, or these.
struct ConstantPayload {
  std::int64_t num;  // rational constants
  std::int64_t den;
  double value;  // rounded value of num/den if rational
};
struct SymbolPayload {
  const char* name;
  std::size_t size;
};

inline const ConstantPayload& ConstantOf(const Node* n) {
  return *std::launder(reinterpret_cast<const ConstantPayload*>(n + 1));
}
inline std::string_view NameOf(const Node* n) {
  const auto& p = *std::launder(reinterpret_cast<const SymbolPayload*>(n + 1));
  return {p.name, p.size};
}

// Each node is its 32-byte header followed by its arguments (or constant /
// symbol payload, the name's characters after it), bump-allocated in large
// chunks: nodes made together sit together, and no node costs a heap
// allocation of its own. Nodes are freed all at once, with the pool.
class NodePool {
 public:
  NodePool();
  ~NodePool();
  NodePool(const NodePool&) = delete;
  NodePool& operator=(const NodePool&) = delete;

  struct Key {
    Kind kind = Kind::kConstant;
    bool rational = false;
    std::int32_t exponent = 0;
    std::int64_t num = 0;
    std::int64_t den = 1;
    double value = 0.0;
    std::string_view name;
    std::span<const Expr> args;
  };

  const Node* Intern(const Key& key) {
    std::uint64_t h = HashKey(key);
    std::size_t mask = table_size_ - 1;
    std::size_t slot = h & mask;
    while (const Node* n = table_[slot]) {
      if (n->hash == h && Matches(*n, key)) return n;
      slot = (slot + 1) & mask;
    }
    const Node* n = Create(key, h);
    table_[slot] = n;
    if (++count_ * 2 > table_size_) Rehash();
    return n;
  }

  std::uint32_t size() const { return static_cast<std::uint32_t>(by_id_.size()); }
  const Node* ById(std::uint32_t id) const { return by_id_.at(id); }
  std::size_t bytes() const { return bytes_; }

  const Node* zero() const { return zero_; }
  const Node* one() const { return one_; }

 private:
  // One multiply per field, one finalising mix.
  static std::uint64_t HashKey(const Key& k) {
    constexpr std::uint64_t kMul = 0x9e3779b97f4a7c15ULL;
    std::uint64_t h = (0x51ed27f3a1c0ffeeULL ^ static_cast<std::uint64_t>(k.kind)) * kMul;
    auto add = [&h](std::uint64_t v) {
      h = (h ^ v) * kMul;
      h ^= h >> 32;
    };
    switch (k.kind) {
      case Kind::kConstant:
        if (k.rational) {
          add(static_cast<std::uint64_t>(k.num));
          add(static_cast<std::uint64_t>(k.den));
        } else {
          add(std::bit_cast<std::uint64_t>(k.value) ^ 0xd1b54a32d192ed03ULL);
        }
        break;
      case Kind::kSymbol:
        add(std::hash<std::string_view>{}(k.name));
        break;
      case Kind::kPow:
        add(static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.exponent)));
        break;
      default:
        break;
    }
    for (const Expr& a : k.args) add(a.id());
    return internal::Mix(0, h);
  }

  static bool Matches(const Node& n, const Key& k) {
    if (n.kind != k.kind || n.num_args != k.args.size()) return false;
    switch (k.kind) {
      case Kind::kConstant: {
        if (n.rational != k.rational) return false;
        const ConstantPayload& c = ConstantOf(&n);
        if (k.rational) return c.num == k.num && c.den == k.den;
        return std::bit_cast<std::uint64_t>(c.value) == std::bit_cast<std::uint64_t>(k.value);
      }
      case Kind::kSymbol:
        return NameOf(&n) == k.name;
      case Kind::kPow:
        if (n.exponent != k.exponent) return false;
        break;
      default:
        break;
    }
    const Expr* args = std::launder(reinterpret_cast<const Expr*>(&n + 1));
    for (std::size_t i = 0; i < k.args.size(); ++i) {
      if (!(args[i] == k.args[i])) return false;
    }
    return true;
  }

  const Node* Create(const Key& k, std::uint64_t h);
  std::byte* Allocate(std::size_t bytes);
  void Rehash();

  const Node** table_ = nullptr;
  std::size_t table_size_ = std::size_t{1} << 13;
  std::size_t count_ = 0;
  std::vector<const Node*> by_id_;
  std::vector<std::unique_ptr<std::byte[]>> arena_;
  std::byte* arena_next_ = nullptr;
  std::size_t arena_left_ = 0;
  std::size_t bytes_ = 0;  // arena chunks and table
  const Node* zero_ = nullptr;
  const Node* one_ = nullptr;
};

// The pool of this thread's current graph: the innermost GraphScope's, else
// the thread's default graph's (made on first use).
extern thread_local constinit NodePool* current_pool;
NodePool& InstallDefaultPool();
inline NodePool& CurrentPool() {
  NodePool* pool = current_pool;
  return pool ? *pool : InstallDefaultPool();
}

}  // namespace bipedgen::symbolic::detail
