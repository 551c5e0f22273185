// A kernel's structural ranks: the order the scheduler numbers the DAG's
// nodes in (kernel_schedule.cc), so that the emitted code depends on the
// expressions' structure only, never on where they sit in memory.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic::internal {

// A total order on the DAG's nodes that depends on structure only: by height,
// then kind, payload, and the (sorted, for + and *) ranks of the children.
// Computed bottom-up, one level at a time: a node is compared through its
// children's ranks, never by walking their sub-DAGs. The rank doubles as a
// dense index 0..size()-1 for the scheduler's per-node arrays.
class Ranker {
 public:
  explicit Ranker(std::span<const Expr> roots) {
    std::vector<Expr> topo = TopologicalOrder(roots);
    const auto n = static_cast<std::uint32_t>(topo.size());
    // rank_ holds topological positions until the ranks are known.
    std::vector<std::uint32_t> height(n);
    std::uint32_t max_height = 0;
    std::size_t edges = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      Expr e = topo[i];
      std::uint32_t h = 0;
      for (const Expr& a : e.args()) h = std::max(h, height[rank_.at(a)] + 1);
      height[i] = h;
      max_height = std::max(max_height, h);
      edges += e.args().size();
      rank_.set(e, i);
    }
    // Counting sort by height.
    std::vector<std::uint32_t> level_begin(static_cast<std::size_t>(max_height) + 2, 0);
    for (std::uint32_t h : height) ++level_begin[h + 1];
    for (std::size_t l = 1; l < level_begin.size(); ++l) level_begin[l] += level_begin[l - 1];
    std::vector<std::uint32_t> by_level(n);
    {
      std::vector<std::uint32_t> fill(level_begin.begin(), level_begin.end() - 1);
      for (std::uint32_t i = 0; i < n; ++i) by_level[fill[height[i]]++] = i;
    }
    std::vector<std::uint32_t> rank_of(n);  // by topological position
    nodes_.resize(n);
    kid_begin_.assign(static_cast<std::size_t>(n) + 1, 0);
    kids_.reserve(edges);
    std::vector<Item> items;
    std::vector<std::uint32_t> scratch;
    std::uint32_t next = 0;
    for (std::uint32_t l = 0; l <= max_height; ++l) {
      items.clear();
      scratch.clear();
      for (std::uint32_t k = level_begin[l]; k < level_begin[l + 1]; ++k) {
        Expr e = topo[by_level[k]];
        Item item{e, by_level[k], static_cast<std::uint32_t>(scratch.size()),
                  static_cast<std::uint32_t>(e.args().size()), 0, 0};
        for (const Expr& a : e.args()) scratch.push_back(rank_of[rank_.at(a)]);
        if (e.kind() == Kind::kAdd || e.kind() == Kind::kMul) {
          std::sort(scratch.begin() + item.kid_begin, scratch.end());
        }
        // Sort keys: kind and exponent, then the first two children's ranks
        // (+1, so that a missing child sorts first, as a shorter sequence).
        item.head = static_cast<std::uint64_t>(e.kind()) << 56;
        if (e.kind() == Kind::kPow) {
          item.head |= static_cast<std::uint64_t>(static_cast<std::uint32_t>(e.exponent()) ^ 0x80000000u);
        }
        const std::uint32_t* kids = scratch.data() + item.kid_begin;
        std::uint64_t first = item.kid_count > 0 ? std::uint64_t{kids[0]} + 1 : 0;
        std::uint64_t second = item.kid_count > 1 ? std::uint64_t{kids[1]} + 1 : 0;
        item.kids2 = first << 32 | second;
        items.push_back(item);
      }
      std::sort(items.begin(), items.end(),
                [&scratch](const Item& a, const Item& b) { return Less(a, b, scratch); });
      for (const Item& item : items) {
        rank_of[item.topo] = next;
        nodes_[next] = item.e;
        auto first = scratch.begin() + item.kid_begin;
        auto begin = kids_.insert(kids_.end(), first, first + item.kid_count);
        std::sort(begin, kids_.end());  // children in rank order (traversal)
        kid_begin_[next + 1] = static_cast<std::uint32_t>(kids_.size());
        ++next;
      }
    }
    for (std::uint32_t r = 0; r < n; ++r) rank_.set(nodes_[r], r);
    edges_ = edges;
  }

  std::uint32_t rank(Expr e) const { return rank_.at(e); }
  bool contains(Expr e) const { return rank_.contains(e); }
  Expr node(std::uint32_t r) const { return nodes_[r]; }
  // The children's ranks, ascending.
  std::span<const std::uint32_t> kids(std::uint32_t r) const {
    return {kids_.data() + kid_begin_[r], kid_begin_[r + 1] - kid_begin_[r]};
  }
  std::size_t size() const { return nodes_.size(); }
  std::size_t edges() const { return edges_; }

 private:
  struct Item {
    Expr e;
    std::uint32_t topo;
    std::uint32_t kid_begin;  // in the level's scratch
    std::uint32_t kid_count;
    std::uint64_t head;   // kind, exponent (order-preserving)
    std::uint64_t kids2;  // the first two children's ranks
  };

  // By kind, payload, then the children's ranks lexicographically; the keys
  // decide most comparisons without touching the nodes.
  static bool Less(const Item& a, const Item& b, const std::vector<std::uint32_t>& kids) {
    if (a.head != b.head) return a.head < b.head;
    switch (a.e.kind()) {
      case Kind::kConstant: {
        double va = a.e.constant_value(), vb = b.e.constant_value();
        if (va != vb) return va < vb;
        if (a.e.is_rational() != b.e.is_rational()) return a.e.is_rational();
        if (a.e.is_rational() && a.e.numerator() != b.e.numerator()) return a.e.numerator() < b.e.numerator();
        if (a.e.is_rational()) return a.e.denominator() < b.e.denominator();
        return false;
      }
      case Kind::kSymbol:
        return a.e.symbol_name() < b.e.symbol_name();
      default:
        break;
    }
    if (a.kids2 != b.kids2) return a.kids2 < b.kids2;
    if (a.kid_count <= 2 || b.kid_count <= 2) return a.kid_count < b.kid_count;
    const std::uint32_t* ka = kids.data() + a.kid_begin;
    const std::uint32_t* kb = kids.data() + b.kid_begin;
    return std::lexicographical_compare(ka, ka + a.kid_count, kb, kb + b.kid_count);
  }

  NodeMap<std::uint32_t> rank_;
  std::vector<Expr> nodes_;  // by rank
  std::vector<std::uint32_t> kid_begin_;
  std::vector<std::uint32_t> kids_;
  std::size_t edges_ = 0;
};

}  // namespace bipedgen::symbolic::internal
