#include <bipedgen/derive/symbolic/graph.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <bipedgen/derive/symbolic/node_pool.h>
#include <bipedgen/derive/symbolic/prefault.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {

namespace detail {

namespace {

// What every pool of the process holds; relaxed: a statistic, not a lock.
std::atomic<std::size_t> live_bytes{0};

constexpr std::size_t Round8(std::size_t n) { return (n + 7) & ~std::size_t{7}; }

// The table lives in zero pages (all slots null), touched as slots fill.
const Node** NewTable(std::size_t size) {
  return static_cast<const Node**>(ZeroedAllocate(size * sizeof(const Node*)));
}

// A grown table is filled at once with the old one's nodes, a quarter of its
// slots spread over all its pages: they are mapped in together.
const Node** NewGrownTable(std::size_t size) {
  const Node** table = NewTable(size);
  PrefaultPages(table, size * sizeof(const Node*));
  return table;
}

}  // namespace

thread_local constinit NodePool* current_pool = nullptr;

// The pool of a thread that installed no GraphScope, freed when the thread ends.
NodePool& InstallDefaultPool() {
  struct ThreadDefault {
    NodePool pool;
    ~ThreadDefault() {
      if (current_pool == &pool) current_pool = nullptr;
    }
  };
  thread_local ThreadDefault fallback;
  current_pool = &fallback.pool;
  return fallback.pool;
}

NodePool::NodePool() {
  table_ = NewTable(table_size_);
  bytes_ = table_size_ * sizeof(const Node*);
  live_bytes.fetch_add(bytes_, std::memory_order_relaxed);
  by_id_.reserve(1 << 12);
  Key z;
  z.kind = Kind::kConstant;
  z.rational = true;
  zero_ = Intern(z);
  z.num = 1;
  z.value = 1.0;
  one_ = Intern(z);
}

NodePool::~NodePool() {
  ZeroedFree(table_, table_size_ * sizeof(const Node*));
  live_bytes.fetch_sub(bytes_, std::memory_order_relaxed);
}

const Node* NodePool::Create(const Key& k, std::uint64_t h) {
  if (by_id_.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::logic_error("symbolic: node pool exhausted (2^32 nodes)");
  }
  std::size_t bytes = sizeof(Node);
  if (k.kind == Kind::kConstant) {
    bytes += sizeof(ConstantPayload);
  } else if (k.kind == Kind::kSymbol) {
    bytes += sizeof(SymbolPayload) + Round8(k.name.size());
  } else {
    bytes += k.args.size() * sizeof(Expr);
  }
  std::byte* memory = Allocate(bytes);
  Node* n = ::new (static_cast<void*>(memory)) Node;
  n->kind = k.kind;
  n->rational = k.rational;
  n->flags = 0;
  if (k.kind == Kind::kConstant && k.rational && k.den == 1 && (k.num == 0 || k.num == 1)) {
    n->flags = k.num == 0 ? Node::kZero : Node::kOne;
  }
  n->num_args = static_cast<std::uint32_t>(k.args.size());
  n->id = static_cast<std::uint32_t>(by_id_.size());
  n->exponent = k.exponent;
  n->hash = h;
  n->term_base = nullptr;
  std::byte* tail = memory + sizeof(Node);
  if (k.kind == Kind::kConstant) {
    ::new (static_cast<void*>(tail)) ConstantPayload{k.num, k.den, k.value};
  } else if (k.kind == Kind::kSymbol) {
    char* name = reinterpret_cast<char*>(tail + sizeof(SymbolPayload));
    std::memcpy(name, k.name.data(), k.name.size());
    ::new (static_cast<void*>(tail)) SymbolPayload{name, k.name.size()};
  } else {
    std::uninitialized_copy(k.args.begin(), k.args.end(), reinterpret_cast<Expr*>(tail));
  }
  by_id_.push_back(n);
  return n;
}

// 8-byte aligned, uninitialised (never zero-filled). A chunk's pages are
// mapped in when it is made, at once: nodes fill it front to back.
std::byte* NodePool::Allocate(std::size_t bytes) {
  if (bytes > arena_left_) {
    std::size_t chunk = std::max<std::size_t>(bytes, std::size_t{1} << 18);
    arena_.push_back(std::unique_ptr<std::byte[]>(new std::byte[chunk]));
    PrefaultPages(arena_.back().get(), chunk);
    arena_next_ = arena_.back().get();
    arena_left_ = chunk;
    bytes_ += chunk;
    live_bytes.fetch_add(chunk, std::memory_order_relaxed);
  }
  std::byte* out = arena_next_;
  arena_next_ += bytes;
  arena_left_ -= bytes;
  return out;
}

void NodePool::Rehash() {
  std::size_t size = table_size_ * 2;
  const Node** table = NewGrownTable(size);
  std::size_t mask = size - 1;
  for (std::size_t i = 0; i < table_size_; ++i) {
    const Node* n = table_[i];
    if (!n) continue;
    std::size_t slot = n->hash & mask;
    while (table[slot]) slot = (slot + 1) & mask;
    table[slot] = n;
  }
  ZeroedFree(table_, table_size_ * sizeof(const Node*));
  const std::size_t grown = (size - table_size_) * sizeof(const Node*);
  bytes_ += grown;
  live_bytes.fetch_add(grown, std::memory_order_relaxed);
  table_ = table;
  table_size_ = size;
}

}  // namespace detail

Graph::Graph() : pool_(std::make_unique<detail::NodePool>()) {}
Graph::~Graph() {
  // A scope left open would point at freed nodes.
  if (detail::current_pool == pool_.get()) detail::current_pool = nullptr;
}

std::uint32_t Graph::node_count() const { return pool_->size(); }
std::size_t Graph::bytes() const { return pool_->bytes(); }

GraphScope::GraphScope(Graph& graph) : previous_(detail::current_pool) { detail::current_pool = graph.pool_.get(); }
GraphScope::~GraphScope() { detail::current_pool = previous_; }

std::size_t LiveGraphBytes() { return detail::live_bytes.load(std::memory_order_relaxed); }

}  // namespace bipedgen::symbolic
