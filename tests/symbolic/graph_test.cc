// Who owns the expressions (derive/symbolic/graph.h): a Graph frees its nodes
// when destroyed, scopes nest, and two threads with their own graphs build the
// same expressions independently.
#include <bipedgen/derive/symbolic/graph.h>

#include <gtest/gtest.h>

#include <string>
#include <thread>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic {
namespace {

// A chain of products and sines (length long enough to fill several arena
// chunks) and the derivative of its first 50 links: the text of both.
std::string BuildChain(int length) {
  const Expr q = Expr::Symbol("q");
  const Expr a[3] = {Expr::Symbol("a"), Expr::Symbol("b"), Expr::Symbol("c")};
  Expr e = q;
  Expr head;
  for (int i = 0; i < length; ++i) {
    e = sin(e * a[i % 3] + Expr(i));
    if (i == 49) head = e;
  }
  return e.ToString() + " | " + Differentiate(head, q).ToString();
}

TEST(symbolic_graph, ReleasesItsMemoryWhenDestroyed) {
  const std::size_t before = LiveGraphBytes();
  {
    Graph graph;
    GraphScope scope(graph);
    BuildChain(20000);
    EXPECT_GT(graph.node_count(), 20000u);
    EXPECT_EQ(NodeCount(), graph.node_count());
    EXPECT_GT(graph.bytes(), std::size_t{1} << 20);
    EXPECT_EQ(LiveGraphBytes(), before + graph.bytes());
  }
  EXPECT_EQ(LiveGraphBytes(), before);
}

TEST(symbolic_graph, ScopesNestAndRestoreTheOuterGraph) {
  Graph outer;
  GraphScope outer_scope(outer);
  const Expr x = Expr::Symbol("x");
  const std::uint32_t outer_nodes = outer.node_count();
  {
    Graph inner;
    GraphScope inner_scope(inner);
    EXPECT_EQ(NodeCount(), inner.node_count());
    const Expr y = Expr::Symbol("y") + Expr(3);
    EXPECT_EQ(y.ToString(), "y + 3");
    EXPECT_EQ(outer.node_count(), outer_nodes);  // nothing went into the outer graph
    EXPECT_TRUE(Expr().IsZero());
  }
  EXPECT_EQ(Expr::Symbol("x"), x);  // interned in the outer graph again
  EXPECT_EQ(outer.node_count(), outer_nodes);
}

TEST(symbolic_graph, EachGraphNumbersItsOwnNodes) {
  std::uint32_t first_id = 0;
  {
    Graph a;
    GraphScope scope(a);
    first_id = Expr::Symbol("x").id();
  }
  Graph b;
  GraphScope scope(b);
  EXPECT_EQ(Expr::Symbol("x").id(), first_id);  // 0 and 1 come first, then x, in every graph
}

TEST(symbolic_graph, TwoThreadsBuildTheSameExpressionsInTheirOwnGraphs) {
  std::string alone;
  {
    Graph graph;
    GraphScope scope(graph);
    alone = BuildChain(3000);
  }
  std::string texts[2];
  auto work = [&texts](int k) {
    Graph graph;
    GraphScope scope(graph);
    texts[k] = BuildChain(3000);
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(texts[0], alone);
  EXPECT_EQ(texts[1], alone);
}

}  // namespace
}  // namespace bipedgen::symbolic
