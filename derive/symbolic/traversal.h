// DAG traversal helpers shared by every pass: a dense map keyed by node id and
// an iterative post-order walk (no recursion, so deep chains cannot overflow
// the stack). Each node reachable from the roots is visited exactly once, so a
// pass over a DAG costs O(nodes + edges), never the size of the expanded tree.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "derive/symbolic/expr.h"

namespace bipedgen::symbolic {

namespace detail {
// Backing store for NodeMap: values plus a generation stamp per id, recycled
// through a per-type free list so a pass costs O(its DAG), not O(pool).
template <typename T>
struct NodeMapStorage {
  std::vector<std::uint32_t> stamp;
  std::vector<T> values;
  std::uint32_t generation = 0;
};

template <typename T>
std::vector<std::unique_ptr<NodeMapStorage<T>>>& NodeMapFreeList() {
  static std::vector<std::unique_ptr<NodeMapStorage<T>>> list;
  return list;
}
}  // namespace detail

// A map from node to T, dense over node ids. Nodes created after the map are
// accepted too (the store grows on demand).
template <typename T>
class NodeMap {
 public:
  NodeMap() {
    auto& free_list = detail::NodeMapFreeList<T>();
    if (free_list.empty()) {
      storage_ = std::make_unique<detail::NodeMapStorage<T>>();
    } else {
      storage_ = std::move(free_list.back());
      free_list.pop_back();
    }
    if (++storage_->generation == 0) {  // wrapped: stale stamps could match
      std::fill(storage_->stamp.begin(), storage_->stamp.end(), 0u);
      storage_->generation = 1;
    }
    Reserve(NodeCount());
  }
  ~NodeMap() {
    if (storage_) detail::NodeMapFreeList<T>().push_back(std::move(storage_));
  }
  NodeMap(const NodeMap&) = delete;
  NodeMap& operator=(const NodeMap&) = delete;

  bool contains(Expr e) const {
    return e.id() < storage_->stamp.size() &&
           storage_->stamp[e.id()] == storage_->generation;
  }
  // Precondition: contains(e).
  const T& at(Expr e) const { return storage_->values[e.id()]; }
  T& at(Expr e) { return storage_->values[e.id()]; }
  const T* find(Expr e) const { return contains(e) ? &storage_->values[e.id()] : nullptr; }
  void set(Expr e, T value) {
    if (e.id() >= storage_->stamp.size()) Reserve(e.id() + 1);
    storage_->stamp[e.id()] = storage_->generation;
    storage_->values[e.id()] = std::move(value);
  }

 private:
  void Reserve(std::size_t n) {
    if (storage_->stamp.size() >= n) return;
    std::size_t size = std::max<std::size_t>(n, storage_->stamp.size() * 2);
    storage_->stamp.resize(size, 0u);
    storage_->values.resize(size);
  }
  std::unique_ptr<detail::NodeMapStorage<T>> storage_;
};

// Visits every node reachable from roots (children in args() order, before
// their parents), each once, calling visit(Expr). descend(Expr) -> bool may
// stop the walk below a node (the node itself is still visited).
template <typename Visit, typename Descend>
void PostOrder(std::span<const Expr> roots, Visit&& visit, Descend&& descend) {
  NodeMap<std::uint8_t> seen;  // 1 = entered, 2 = done
  struct Frame {
    Expr node;
    std::uint32_t next;
    std::uint32_t end;
  };
  std::vector<Frame> stack;
  for (const Expr& root : roots) {
    if (seen.contains(root)) continue;
    seen.set(root, 1);
    stack.push_back({root, 0, descend(root) ? static_cast<std::uint32_t>(root.args().size()) : 0u});
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next < top.end) {
        Expr child = top.node.args()[top.next++];
        if (!seen.contains(child)) {
          seen.set(child, 1);
          std::uint32_t end =
              descend(child) ? static_cast<std::uint32_t>(child.args().size()) : 0u;
          stack.push_back({child, 0, end});
        }
        continue;
      }
      Expr done = top.node;
      stack.pop_back();
      seen.set(done, 2);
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
