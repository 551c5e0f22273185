#include <bipedgen/derive/symbolic/substitute.h>

#include <stdexcept>

#include <bipedgen/derive/symbolic/small_vec.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {

Expr Rebuild(Expr e, std::span<const Expr> args) {
  auto old = e.args();
  bool same = true;
  for (std::size_t i = 0; i < args.size() && same; ++i) same = args[i] == old[i];
  if (same) return e;
  switch (e.kind()) {
    case Kind::kConstant:
    case Kind::kSymbol:
      return e;
    case Kind::kAdd:
      return Sum(args);
    case Kind::kMul:
      return Product(args);
    case Kind::kPow:
      return pow(args[0], e.exponent());
    case Kind::kSin:
      return sin(args[0]);
    case Kind::kCos:
      return cos(args[0]);
    case Kind::kSqrt:
      return sqrt(args[0]);
    case Kind::kAbs:
      return abs(args[0]);
    case Kind::kLess:
      return less(args[0], args[1]);
    case Kind::kSelect:
      return select(args[0], args[1], args[2]);
  }
  throw std::logic_error("symbolic: unknown node kind in Rebuild");
}

std::vector<Expr> Substitute(std::span<const Expr> fs, const SubstitutionMap& map) {
  if (map.empty()) return {fs.begin(), fs.end()};
  NodeMap<Expr> memo;
  detail::SmallVec<Expr, 8> args;
  PostOrder(
      fs,
      [&](Expr e) {
        auto it = map.find(e);
        if (it != map.end()) {
          memo.set(e, it->second);
          return;
        }
        args.clear();
        for (const Expr& a : e.args()) args.push_back(memo.at(a));
        memo.set(e, Rebuild(e, args.span()));
      },
      [&](Expr e) { return map.find(e) == map.end(); });
  std::vector<Expr> out;
  out.reserve(fs.size());
  for (const Expr& f : fs) out.push_back(memo.at(f));
  return out;
}

Expr Substitute(Expr f, const SubstitutionMap& map) {
  return Substitute(std::span<const Expr>(&f, 1), map)[0];
}

}  // namespace bipedgen::symbolic
