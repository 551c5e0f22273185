// Who owns the expressions: a Graph holds every node built while it is the
// current graph of a thread, and frees them all when it is destroyed.
//
//   symbolic::Graph graph;               // one derivation's expressions
//   symbolic::GraphScope scope(graph);   // current on this thread until scope ends
//   Expr x = Expr::Symbol("x");          // x belongs to graph
//
// Expr's operators and constructors take no graph argument (model code reads
// 2.0 * x), so the graph they build into is the thread's current one: the
// innermost GraphScope's, else the thread's own default graph, which lives
// until the thread ends. A derivation that creates its own Graph (the derive
// command, derive::GenerateKernels) frees its memory when it returns, and two
// threads with their own graphs build expressions independently.
//
// Preconditions: an Expr is used only while its graph lives, and only on a
// thread whose current graph is its own (combining nodes of two graphs is
// undefined). A Graph is used by one thread at a time; it outlives its scopes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

namespace bipedgen::symbolic {

namespace detail {
class NodePool;
}

class Graph {
 public:
  Graph();
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  // Nodes made so far (ids are 0 .. node_count()-1).
  std::uint32_t node_count() const;
  // Memory held for the nodes (their arena chunks) and the hash table; the id
  // index (a pointer a node, an ordinary vector) is not counted.
  std::size_t bytes() const;

 private:
  friend class GraphScope;
  std::unique_ptr<detail::NodePool> pool_;
};

// Makes graph the current graph of this thread for the scope's lifetime, then
// restores the one before (scopes nest).
class GraphScope {
 public:
  explicit GraphScope(Graph& graph);
  ~GraphScope();
  GraphScope(const GraphScope&) = delete;
  GraphScope& operator=(const GraphScope&) = delete;

 private:
  detail::NodePool* previous_;
};

// Graph::bytes() summed over every graph of the process (what tests of release read).
std::size_t LiveGraphBytes();

}  // namespace bipedgen::symbolic
