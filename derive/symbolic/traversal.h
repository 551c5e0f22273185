// DAG traversal helpers shared by every pass: a dense map keyed by node id and
// an iterative post-order walk (no recursion, so deep chains cannot overflow
// the stack). Each node reachable from the roots is visited exactly once, so a
// pass over a DAG costs O(nodes + edges), never the size of the expanded tree.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {

namespace detail {
// Zero-filled memory whose pages cost nothing until touched (anonymous
// mappings; calloc where those are not available). Growing keeps the contents.
void* ZeroedAllocate(std::size_t bytes);
void* ZeroedGrow(void* p, std::size_t old_bytes, std::size_t new_bytes);
void ZeroedFree(void* p, std::size_t bytes);

// Backing store for NodeMap: one slot (generation stamp and value) per id, so a
// look-up touches one cache line; recycled through a per-type, per-thread free list so a
// pass costs O(its DAG), not O(pool). The slots are zeroed pages: zero stamps
// mean "absent" (generations start at 1) and values are written before they
// are read, so nothing is initialised by hand and only the pages of the ids a
// pass uses are ever touched; capacity is reserved well ahead of the pool.
template <typename T>
struct NodeMapStorage {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
  struct Slot {
    std::uint32_t stamp;
    [[no_unique_address]] T value;
  };
  NodeMapStorage() = default;
  NodeMapStorage(const NodeMapStorage&) = delete;
  NodeMapStorage& operator=(const NodeMapStorage&) = delete;
  ~NodeMapStorage() { ZeroedFree(slots, size * sizeof(Slot)); }

  // Slots for ids up to n (at least).
  void Reserve(std::size_t n) {
    if (size >= n) return;
    constexpr std::size_t kMinimum = (std::size_t{1} << 20) / sizeof(Slot);  // 1 MiB of address space
    std::size_t grown = std::max({n + n / 2, size * 2, kMinimum});
    slots = static_cast<Slot*>(slots ? ZeroedGrow(slots, size * sizeof(Slot), grown * sizeof(Slot))
                                     : ZeroedAllocate(grown * sizeof(Slot)));
    size = grown;
  }

  Slot* slots = nullptr;
  std::size_t size = 0;
  std::uint32_t generation = 0;
};

// Per thread: the storages are reused by the passes of one thread only.
template <typename T>
std::vector<std::unique_ptr<NodeMapStorage<T>>>& NodeMapFreeList() {
  thread_local std::vector<std::unique_ptr<NodeMapStorage<T>>> list;
  return list;
}

template <typename T>
std::unique_ptr<NodeMapStorage<T>> AcquireStorage() {
  auto& free_list = NodeMapFreeList<T>();
  std::unique_ptr<NodeMapStorage<T>> s;
  if (free_list.empty()) {
    s = std::make_unique<NodeMapStorage<T>>();
  } else {
    s = std::move(free_list.back());
    free_list.pop_back();
  }
  if (++s->generation == 0) {  // wrapped: stale stamps could match
    for (std::size_t i = 0; i < s->size; ++i) s->slots[i].stamp = 0;
    s->generation = 1;
  }
  s->Reserve(NodeCount());
  return s;
}

struct Empty {};
}  // namespace detail

// A map from node to T, dense over node ids. Nodes created after the map are
// accepted too (the store grows on demand).
template <typename T>
class NodeMap {
 public:
  NodeMap() : storage_(detail::AcquireStorage<T>()) {}
  ~NodeMap() {
    if (storage_) detail::NodeMapFreeList<T>().push_back(std::move(storage_));
  }
  NodeMap(const NodeMap&) = delete;
  NodeMap& operator=(const NodeMap&) = delete;

  bool contains(Expr e) const {
    return e.id() < storage_->size && storage_->slots[e.id()].stamp == storage_->generation;
  }
  // Precondition: contains(e).
  const T& at(Expr e) const { return storage_->slots[e.id()].value; }
  T& at(Expr e) { return storage_->slots[e.id()].value; }
  const T* find(Expr e) const { return contains(e) ? &storage_->slots[e.id()].value : nullptr; }
  void set(Expr e, T value) {
    if (e.id() >= storage_->size) storage_->Reserve(std::size_t{e.id()} + 1);
    auto& slot = storage_->slots[e.id()];
    slot.stamp = storage_->generation;
    slot.value = std::move(value);
  }

 private:
  std::unique_ptr<detail::NodeMapStorage<T>> storage_;
};

// A set of nodes, dense over node ids (generation stamps only).
class NodeSet {
 public:
  NodeSet() : storage_(detail::AcquireStorage<detail::Empty>()) {}
  ~NodeSet() {
    if (storage_) detail::NodeMapFreeList<detail::Empty>().push_back(std::move(storage_));
  }
  NodeSet(const NodeSet&) = delete;
  NodeSet& operator=(const NodeSet&) = delete;

  bool contains(Expr e) const {
    return e.id() < storage_->size && storage_->slots[e.id()].stamp == storage_->generation;
  }
  // Adds e; false if it was there already.
  bool insert(Expr e) {
    if (e.id() >= storage_->size) storage_->Reserve(std::size_t{e.id()} + 1);
    std::uint32_t& stamp = storage_->slots[e.id()].stamp;
    if (stamp == storage_->generation) return false;
    stamp = storage_->generation;
    return true;
  }

 private:
  std::unique_ptr<detail::NodeMapStorage<detail::Empty>> storage_;
};

// Visits every node reachable from roots (children in args() order, before
// their parents), each once, calling visit(Expr). descend(Expr) -> bool may
// stop the walk below a node (the node itself is still visited).
template <typename Visit, typename Descend>
void PostOrder(std::span<const Expr> roots, Visit&& visit, Descend&& descend) {
  NodeSet seen;
  struct Frame {
    const Expr* next;
    const Expr* end;
    Expr node;
  };
  std::vector<Frame> stack;
  auto push = [&](Expr e) {
    auto args = descend(e) ? e.args() : std::span<const Expr>();
    stack.push_back({args.data(), args.data() + args.size(), e});
  };
  for (const Expr& root : roots) {
    if (!seen.insert(root)) continue;
    push(root);
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next != top.end) {
        Expr child = *top.next++;
        if (seen.insert(child)) push(child);
        continue;
      }
      Expr done = top.node;
      stack.pop_back();
      visit(done);
    }
  }
}

template <typename Visit>
void PostOrder(std::span<const Expr> roots, Visit&& visit) {
  PostOrder(roots, std::forward<Visit>(visit), [](Expr) { return true; });
}

// All nodes reachable from roots, children before parents.
inline std::vector<Expr> TopologicalOrder(std::span<const Expr> roots) {
  std::vector<Expr> order;
  PostOrder(roots, [&](Expr e) { order.push_back(e); });
  return order;
}

}  // namespace bipedgen::symbolic
