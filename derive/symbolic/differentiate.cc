#include <bipedgen/derive/symbolic/differentiate.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/small_vec.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {
namespace {

// Forward-mode tangent propagation. Seed(symbol) gives the symbol's tangent;
// every other node's tangent follows from its children's in one DAG pass.
template <typename Seed>
class Forward {
 public:
  explicit Forward(Seed seed) : seed_(std::move(seed)) {}

  std::vector<Expr> Run(std::span<const Expr> roots) {
    return Run(roots, [](Expr) { return true; });
  }

  // The same, where relevant(e) is false only for nodes whose tangent is 0
  // (free of every seeded symbol): their sub-DAGs are not walked. The other
  // nodes are reached in the same order as by the full walk, so the same
  // nodes are made in the same order.
  template <typename Relevant>
  std::vector<Expr> Run(std::span<const Expr> roots, Relevant&& relevant) {
    PostOrder(roots, [&](Expr e) { memo_.set(e, relevant(e) ? Rule(e) : Expr(0)); }, relevant);
    std::vector<Expr> out;
    out.reserve(roots.size());
    for (const Expr& r : roots) out.push_back(memo_.at(r));
    return out;
  }

 private:
  Expr T(Expr e) const { return memo_.at(e); }

  Expr Rule(Expr e) {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant:
        return Expr(0);
      case Kind::kSymbol:
        return seed_(e);
      case Kind::kAdd: {
        detail::SmallVec<Expr, 8> terms;
        for (const Expr& a : args) {
          if (!T(a).IsZero()) terms.push_back(T(a));
        }
        return terms.empty() ? Expr(0) : Sum(terms.span());
      }
      case Kind::kMul: {
        detail::SmallVec<Expr, 8> terms;
        detail::SmallVec<Expr, 8> parts;
        for (std::size_t i = 0; i < args.size(); ++i) {
          if (T(args[i]).IsZero()) continue;
          parts.clear();
          for (std::size_t j = 0; j < args.size(); ++j) {
            if (j != i) parts.push_back(args[j]);
          }
          parts.push_back(T(args[i]));
          terms.push_back(Product(parts.span()));
        }
        return terms.empty() ? Expr(0) : Sum(terms.span());
      }
      case Kind::kPow: {
        Expr t = T(args[0]);
        if (t.IsZero()) return Expr(0);
        int n = e.exponent();
        Expr parts[3] = {Expr(n), pow(args[0], n - 1), t};
        return Product(parts);
      }
      case Kind::kSin: {
        Expr t = T(args[0]);
        return t.IsZero() ? Expr(0) : cos(args[0]) * t;
      }
      case Kind::kCos: {
        Expr t = T(args[0]);
        if (t.IsZero()) return Expr(0);
        Expr parts[3] = {Expr(-1), sin(args[0]), t};
        return Product(parts);
      }
      case Kind::kSqrt: {
        Expr t = T(args[0]);
        if (t.IsZero()) return Expr(0);
        Expr parts[3] = {Expr::Rational(1, 2), t, pow(e, -1)};
        return Product(parts);
      }
      case Kind::kAbs: {
        Expr t = T(args[0]);
        if (t.IsZero()) return Expr(0);
        return select(less(args[0], Expr(0)), Expr(-1), Expr(1)) * t;
      }
      case Kind::kLess:
        return Expr(0);
      case Kind::kSelect:
        return select(args[0], T(args[1]), T(args[2]));
    }
    throw std::logic_error("symbolic: unknown node kind in Differentiate");
  }

  Seed seed_;
  NodeMap<Expr> memo_;
};

void RequireSymbol(Expr e, const char* where) {
  if (!e.is_symbol()) {
    throw std::invalid_argument(fmt::format(
        "{}: expected a symbol to differentiate by, got the {} node '{}' (hint: use Expr::Symbol)", where,
        KindName(e.kind()), e.ToString()));
  }
}

std::unordered_map<Expr, Expr> SeedMap(std::span<const Expr> vars, std::span<const Expr> v,
                                       const char* where) {
  if (vars.size() != v.size()) {
    throw std::invalid_argument(fmt::format("{}: expected one direction entry per variable ({}), got {}",
                                            where, vars.size(), v.size()));
  }
  std::unordered_map<Expr, Expr> seeds;
  seeds.reserve(vars.size());
  for (std::size_t i = 0; i < vars.size(); ++i) {
    RequireSymbol(vars[i], where);
    if (!seeds.emplace(vars[i], v[i]).second) {
      throw std::invalid_argument(
          fmt::format("{}: variable '{}' appears twice", where, vars[i].symbol_name()));
    }
  }
  return seeds;
}

template <typename Map>
auto MapSeed(const Map& map) {
  return [&map](Expr s) {
    auto it = map.find(s);
    return it == map.end() ? Expr(0) : it->second;
  };
}

}  // namespace

Expr Differentiate(Expr f, Expr symbol) { return Differentiate(std::span<const Expr>(&f, 1), symbol)[0]; }

std::vector<Expr> Differentiate(std::span<const Expr> fs, Expr symbol) {
  RequireSymbol(symbol, "Differentiate");
  Forward forward([symbol](Expr s) { return s == symbol ? Expr(1) : Expr(0); });
  return forward.Run(fs);
}

std::vector<Expr> Gradient(Expr f, std::span<const Expr> vars) {
  std::vector<Expr> out;
  out.reserve(vars.size());
  for (const Expr& v : vars) out.push_back(Differentiate(f, v));
  return out;
}

std::vector<std::vector<Expr>> Jacobian(std::span<const Expr> fs, std::span<const Expr> vars) {
  std::vector<std::vector<Expr>> jac(fs.size(), std::vector<Expr>(vars.size()));
  for (const Expr& v : vars) RequireSymbol(v, "Differentiate");
  // Which variables each node depends on, for up to 64 at a time: a column's
  // pass skips the sub-DAGs free of its variable (most of the DAG for a
  // speed or an acceleration), whose tangents are 0.
  for (std::size_t first = 0; first < vars.size(); first += 64) {
    const std::size_t count = std::min<std::size_t>(64, vars.size() - first);
    NodeMap<std::uint64_t> depends;
    PostOrder(fs, [&](Expr e) {
      std::uint64_t mask = 0;
      if (e.is_symbol()) {
        for (std::size_t j = 0; j < count; ++j)
          if (e == vars[first + j]) mask |= std::uint64_t{1} << j;
      }
      for (const Expr& a : e.args()) mask |= depends.at(a);
      depends.set(e, mask);
    });
    for (std::size_t j = 0; j < count; ++j) {
      const Expr symbol = vars[first + j];
      const std::uint64_t bit = std::uint64_t{1} << j;
      Forward forward([symbol](Expr s) { return s == symbol ? Expr(1) : Expr(0); });
      const std::vector<Expr> column = forward.Run(fs, [&](Expr e) { return (depends.at(e) & bit) != 0; });
      for (std::size_t i = 0; i < fs.size(); ++i) jac[i][first + j] = column[i];
    }
  }
  return jac;
}

Expr DirectionalDerivative(Expr f, std::span<const Expr> vars, std::span<const Expr> v) {
  return DirectionalDerivative(std::span<const Expr>(&f, 1), vars, v)[0];
}

std::vector<Expr> DirectionalDerivative(std::span<const Expr> fs, std::span<const Expr> vars,
                                        std::span<const Expr> v) {
  auto seeds = SeedMap(vars, v, "DirectionalDerivative");
  Forward forward(MapSeed(seeds));
  return forward.Run(fs);
}

Expr TimeDerivative(Expr f, const RateMap& rates) {
  return TimeDerivative(std::span<const Expr>(&f, 1), rates)[0];
}

std::vector<Expr> TimeDerivative(std::span<const Expr> fs, const RateMap& rates) {
  for (const auto& [s, rate] : rates) RequireSymbol(s, "TimeDerivative");
  Forward forward(MapSeed(rates));
  return forward.Run(fs);
}

}  // namespace bipedgen::symbolic
