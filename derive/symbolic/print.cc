// The printer of expressions as text (print.h): shared sub-expressions
// printed once, texts kept as segments over each other.
#include <bipedgen/derive/symbolic/print.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/expr_internal.h>
#include <bipedgen/derive/symbolic/small_vec.h>
#include <bipedgen/derive/symbolic/traversal.h>

namespace bipedgen::symbolic {

using detail::Node;
using detail::SmallVec;
using namespace internal;  // NOLINT(google-build-using-namespace)

namespace {

// ---------------------------------------------------------------- printing

// The text of a node is its printed form P, cut to kMaxPrinted characters
// plus "..." when longer. Texts are not materialised: each node's P is a list
// of segments (literals and references to the children's texts), so printing
// a DAG costs O(nodes + edges) whatever the lengths, and only the root's text
// (at most kMaxPrinted + 3 characters) is ever copied out. Operands are
// sorted by comparing these ropes lazily, chunk by chunk.

constexpr int kPrecSum = 1;
constexpr int kPrecProduct = 2;
constexpr int kPrecPower = 3;
constexpr int kPrecAtom = 4;
constexpr std::uint32_t kMaxPrinted = 8192;  // per node: bounds memory on shared DAGs
constexpr char kDots[] = "...";
constexpr std::uint64_t kFlat = 256;  // texts up to this long are stored flat

std::string ShortestDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace

namespace detail {

class TextPrinter::Impl {
 public:
  std::string Text(Expr root) {
    PostOrder(
        std::span<const Expr>(&root, 1),
        [&](Expr e) {
          if (!index_.contains(e)) Print(e);
        },
        [&](Expr e) { return !index_.contains(e); });
    const Entry& r = entries_[index_.at(root)];
    std::string out;
    out.reserve(r.length);
    Cursor c(*this);
    c.Start(segments_.data() + r.begin, r.count, r.capped ? kMaxPrinted : r.length);
    for (std::string_view chunk = c.Next(); !chunk.empty(); chunk = c.Next()) out.append(chunk);
    if (r.capped) out += "...";
    return out;
  }

 private:
  struct Segment {
    const char* text;      // nullptr: the text of entry `node`
    std::uint32_t length;  // characters
    std::uint32_t node;
  };
  struct Entry {
    std::uint32_t begin = 0;   // segments_[begin, begin + count) is P
    std::uint32_t count = 0;
    std::uint32_t length = 0;  // length of the text (with the cut and "...")
    bool capped = false;
    bool flat = false;  // P is one literal (short texts)
    std::uint8_t prec = kPrecAtom;
  };
  // A range of a segment vector: one operand while sorting.
  struct Part {
    std::uint32_t begin;
    std::uint32_t end;
    bool negative;
  };

  // Characters of a rope, in chunks.
  class Cursor {
   public:
    explicit Cursor(const Impl& p) : p_(p) {}
    void Start(const Segment* segs, std::uint32_t count, std::uint32_t budget) {
      stack_.clear();
      produced_ = 0;
      Push(segs, count, budget);
    }
    // The next chunk; empty at the end.
    std::string_view Next() {
      while (!stack_.empty()) {
        Frame& f = stack_.back();
        if (f.budget == 0 || f.seg == f.end) {
          stack_.pop_back();
          continue;
        }
        const Segment& s = *f.seg;
        if (s.text) {
          std::uint32_t n = std::min(s.length - f.off, f.budget);
          const char* out = s.text + f.off;
          f.off += n;
          f.budget -= n;
          if (f.off == s.length) {
            ++f.seg;
            f.off = 0;
          }
          produced_ += n;
          return {out, n};
        }
        const Entry& child = p_.entries_[s.node];
        if (f.off == 0) {  // descend into the child's P, cut to what it prints
          std::uint32_t budget = std::min(f.budget, child.capped ? kMaxPrinted : child.length);
          f.budget -= budget;
          f.off = 1;
          Push(p_.segments_.data() + child.begin, child.count, budget);  // f is invalid from here
          continue;
        }
        if (child.capped && f.off < 4) {  // back from the child: its "...", off - 1 dots done
          std::uint32_t n = std::min<std::uint32_t>(4 - f.off, f.budget);
          const char* out = kDots + (f.off - 1);
          f.off += n;
          f.budget -= n;
          if (f.off == 4) {
            ++f.seg;
            f.off = 0;
          }
          produced_ += n;
          return {out, n};
        }
        ++f.seg;
        f.off = 0;
      }
      return {};
    }
    // At the start of a reference (with no chunk pending): the node and the
    // budget its text would get.
    bool AtReference(std::uint32_t* node, std::uint32_t* budget) {
      while (!stack_.empty() && (stack_.back().budget == 0 || stack_.back().seg == stack_.back().end)) {
        stack_.pop_back();
      }
      if (stack_.empty()) return false;
      const Frame& f = stack_.back();
      if (f.seg->text || f.off != 0) return false;
      const Entry& child = p_.entries_[f.seg->node];
      *node = f.seg->node;
      *budget = std::min(f.budget, child.capped ? kMaxPrinted : child.length);
      return true;
    }
    // After AtReference: passes over the reference's text (budget characters).
    void Skip(std::uint32_t budget) {
      Frame& f = stack_.back();
      f.budget -= budget;
      f.off = 1;
      produced_ += budget;
    }
    // After AtReference: enters the reference; returns the new frame's serial.
    std::uint64_t Descend(std::uint32_t budget) {
      Frame& f = stack_.back();
      const Entry& child = p_.entries_[f.seg->node];
      f.budget -= budget;
      f.off = 1;
      Push(p_.segments_.data() + child.begin, child.count, budget);
      return stack_.back().serial;
    }
    std::size_t depth() const { return stack_.size(); }
    // Whether the frame entered at `depth` with `serial` is still open.
    bool Open(std::size_t depth, std::uint64_t serial) const {
      return depth <= stack_.size() && stack_[depth - 1].serial == serial;
    }
    std::uint64_t produced() const { return produced_; }

   private:
    struct Frame {
      const Segment* seg;
      const Segment* end;
      std::uint32_t off;     // literal: characters done; reference: 0 before, 1.. after the child
      std::uint32_t budget;  // characters this frame may still produce
      std::uint64_t serial;
    };
    void Push(const Segment* begin, std::uint32_t count, std::uint32_t budget) {
      stack_.push_back({begin, begin + count, 0, budget, ++serial_});
    }
    const Impl& p_;
    std::vector<Frame> stack_;
    std::uint64_t produced_ = 0;  // characters returned since Start
    std::uint64_t serial_ = 0;
  };

  // Remembered comparisons of two nodes' texts: they first differ at offset
  // lcp, and sign is the comparison there. Keyed by (smaller, larger) index.
  struct Memo {
    std::uint64_t key = ~std::uint64_t{0};
    std::uint32_t lcp = 0;
    int sign = 0;
  };
  static std::uint64_t MemoKey(std::uint32_t a, std::uint32_t b) {
    return a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a);
  }
  const Memo* FindMemo(std::uint64_t key) const {
    if (memo_.empty()) return nullptr;
    std::size_t mask = memo_.size() - 1;
    for (std::size_t slot = Mix(0, key) & mask;; slot = (slot + 1) & mask) {
      if (memo_[slot].key == key) return &memo_[slot];
      if (memo_[slot].key == ~std::uint64_t{0}) return nullptr;
    }
  }
  void AddMemo(std::uint32_t a, std::uint32_t b, std::uint32_t lcp, int sign) {
    if (2 * (memo_count_ + 1) > memo_.size()) {
      std::vector<Memo> old = std::move(memo_);
      memo_.assign(std::max<std::size_t>(1024, 2 * old.size()), Memo{});
      memo_count_ = 0;
      for (const Memo& m : old) {
        if (m.key != ~std::uint64_t{0}) Insert(m);
      }
    }
    Insert({MemoKey(a, b), lcp, a < b ? sign : -sign});
  }
  void Insert(const Memo& m) {
    std::size_t mask = memo_.size() - 1;
    for (std::size_t slot = Mix(0, m.key) & mask;; slot = (slot + 1) & mask) {
      if (memo_[slot].key == m.key) return;
      if (memo_[slot].key == ~std::uint64_t{0}) {
        memo_[slot] = m;
        ++memo_count_;
        return;
      }
    }
  }

  // Three-way comparison of two ropes as strings (memcmp order, then length).
  // Where both sides reach a reference at the same offset, the same node is
  // skipped whole, and two different nodes are compared once: the outcome is
  // remembered, so shared deep prefixes are not walked again and again.
  int Compare(const Segment* a, std::uint32_t na, const Segment* b, std::uint32_t nb) {
    if (na > 0 && nb > 0 && a[0].text && b[0].text) {  // most texts differ in their first literal
      std::size_t n = std::min(a[0].length, b[0].length);
      if (int r = std::memcmp(a[0].text, b[0].text, n); r != 0) return r < 0 ? -1 : 1;
    }
    Cursor& ca_cursor = cursor_a_;
    Cursor& cb_cursor = cursor_b_;
    ca_cursor.Start(a, na, std::numeric_limits<std::uint32_t>::max());
    cb_cursor.Start(b, nb, std::numeric_limits<std::uint32_t>::max());
    pairs_.clear();
    // Records, for every pair of texts entered together and still open, that
    // they first differ at offset `at` (from the start of the comparison).
    auto finish = [&](int sign, std::uint64_t at) {
      for (const Pair& p : pairs_) {
        if (ca_cursor.Open(p.depth_a, p.serial_a) && cb_cursor.Open(p.depth_b, p.serial_b)) {
          AddMemo(p.node_a, p.node_b, static_cast<std::uint32_t>(at - p.start), sign);
        }
      }
      return sign;
    };
    std::string_view ca, cb;
    while (true) {
      if (ca.empty() && cb.empty()) {
        std::uint32_t node_a = 0, node_b = 0, budget_a = 0, budget_b = 0;
        while (ca_cursor.AtReference(&node_a, &budget_a) && cb_cursor.AtReference(&node_b, &budget_b)) {
          if (node_a == node_b && budget_a == budget_b) {  // the same text on both sides
            ca_cursor.Skip(budget_a);
            cb_cursor.Skip(budget_b);
            continue;
          }
          if (node_a != node_b) {
            if (const Memo* m = FindMemo(MemoKey(node_a, node_b)); m && m->lcp < budget_a && m->lcp < budget_b) {
              int sign = node_a < node_b ? m->sign : -m->sign;
              return finish(sign, ca_cursor.produced() + m->lcp);
            }
          }
          Pair pair{node_a, node_b, 0, 0, 0, 0, ca_cursor.produced()};
          pair.serial_a = ca_cursor.Descend(budget_a);
          pair.serial_b = cb_cursor.Descend(budget_b);
          pair.depth_a = ca_cursor.depth();
          pair.depth_b = cb_cursor.depth();
          if (node_a != node_b) pairs_.push_back(pair);
        }
      }
      if (ca.empty()) ca = ca_cursor.Next();
      if (cb.empty()) cb = cb_cursor.Next();
      if (ca.empty() || cb.empty()) return static_cast<int>(!ca.empty()) - static_cast<int>(!cb.empty());
      std::size_t n = std::min(ca.size(), cb.size());
      if (int r = std::memcmp(ca.data(), cb.data(), n); r != 0) {
        std::size_t i = 0;
        while (ca[i] == cb[i]) ++i;
        std::uint64_t at = ca_cursor.produced() - ca.size() + i;
        return finish(r < 0 ? -1 : 1, at);
      }
      ca.remove_prefix(n);
      cb.remove_prefix(n);
    }
  }

  // Sorts parts (ranges of segs) by text, then positive before negative.
  void SortParts(std::vector<Segment>& segs, Part* begin, Part* end) {
    if (end - begin < 2) return;
    std::sort(begin, end, [&](const Part& x, const Part& y) {
      int r = Compare(segs.data() + x.begin, x.end - x.begin, segs.data() + y.begin, y.end - y.begin);
      if (r != 0) return r < 0;
      return x.negative < y.negative;
    });
  }

  char* Reserve(std::size_t n) {
    if (n > arena_left_) {
      std::size_t chunk = std::max<std::size_t>(n, 16384);
      arena_.push_back(std::unique_ptr<char[]>(new char[chunk]));
      arena_next_ = arena_.back().get();
      arena_left_ = chunk;
    }
    char* out = arena_next_;
    arena_next_ += n;
    arena_left_ -= n;
    return out;
  }
  const char* Store(std::string_view s) {
    char* out = Reserve(s.size());
    std::memcpy(out, s.data(), s.size());
    return out;
  }
  static Segment Lit(const char* text, std::size_t n) { return {text, static_cast<std::uint32_t>(n), 0}; }
  static Segment Lit(std::string_view s) { return Lit(s.data(), s.size()); }
  Segment Owned(std::string_view s) { return Lit(Store(s), s.size()); }
  Segment Integer(std::int64_t v) {
    char buf[24];
    auto res = std::to_chars(buf, buf + sizeof(buf), v);
    return Owned(std::string_view(buf, static_cast<std::size_t>(res.ptr - buf)));
  }
  // The text of e: its flat literal when short, else a reference.
  Segment Ref(Expr e) const {
    std::uint32_t i = index_.at(e);
    const Entry& entry = entries_[i];
    if (entry.flat) return segments_[entry.begin];
    return {nullptr, entry.length, i};
  }
  // Paren(Of(e), min_prec)
  void Paren(std::vector<Segment>& out, Expr e, int min_prec) const {
    if (entries_[index_.at(e)].prec >= min_prec) {
      out.push_back(Ref(e));
    } else {
      out.push_back(Lit("("));
      out.push_back(Ref(e));
      out.push_back(Lit(")"));
    }
  }
  // Constant text and precedence.
  std::pair<Segment, int> ConstantText(const Number& n) {
    if (n.rational) {
      if (n.den == 1) return {Integer(n.num), n.num < 0 ? kPrecSum : kPrecAtom};
      char num[24], den[24];
      auto rn = std::to_chars(num, num + sizeof(num), n.num);
      auto rd = std::to_chars(den, den + sizeof(den), n.den);
      std::string text(num, rn.ptr);
      text += '/';
      text.append(den, rd.ptr);
      return {Owned(text), n.num < 0 ? kPrecSum : kPrecProduct};
    }
    return {Owned(ShortestDouble(n.value)), n.value < 0 ? kPrecSum : kPrecAtom};
  }

  void AppendJoined(std::vector<Segment>& out, const std::vector<Segment>& segs, const Part* begin, const Part* end) {
    for (const Part* p = begin; p != end; ++p) {
      if (p != begin) out.push_back(Lit("*"));
      out.insert(out.end(), segs.begin() + p->begin, segs.begin() + p->end);
    }
  }

  // |coef| * factors as "a*b/(c*d)" into out. coef must be non-negative.
  void Product(std::vector<Segment>& out, const Number& coef, std::span<const Expr> factors) {
    prod_segs_.clear();
    num_.clear();
    den_.clear();
    for (const Expr& f : factors) {
      auto begin = static_cast<std::uint32_t>(prod_segs_.size());
      if (f.kind() == Kind::kPow && f.exponent() < 0) {
        Paren(prod_segs_, f.args()[0], kPrecAtom);
        if (f.exponent() != -1) {
          prod_segs_.push_back(Lit("^"));
          prod_segs_.push_back(Integer(-std::int64_t{f.exponent()}));
        }
        den_.push_back({begin, static_cast<std::uint32_t>(prod_segs_.size()), false});
      } else {
        Paren(prod_segs_, f, kPrecProduct);
        num_.push_back({begin, static_cast<std::uint32_t>(prod_segs_.size()), false});
      }
    }
    SortParts(prod_segs_, num_.data(), num_.data() + num_.size());
    SortParts(prod_segs_, den_.data(), den_.data() + den_.size());
    bool has_coef_num = false, has_coef_den = false;
    Segment coef_num{}, coef_den{};
    if (coef.rational) {
      if (coef.num != 1) {
        coef_num = Integer(coef.num);
        has_coef_num = true;
      }
      if (coef.den != 1) {
        coef_den = Integer(coef.den);
        has_coef_den = true;
      }
    } else {
      coef_num = Owned(ShortestDouble(coef.value));
      has_coef_num = true;
    }
    if (has_coef_num) {
      out.push_back(coef_num);
      if (!num_.empty()) out.push_back(Lit("*"));
    } else if (num_.empty()) {
      out.push_back(Lit("1"));
    }
    AppendJoined(out, prod_segs_, num_.data(), num_.data() + num_.size());
    if (!has_coef_den && den_.empty()) return;
    out.push_back(Lit("/"));
    bool single = den_.size() + (has_coef_den ? 1 : 0) == 1;
    if (!single) out.push_back(Lit("("));
    if (has_coef_den) {
      out.push_back(coef_den);
      if (!den_.empty()) out.push_back(Lit("*"));
    }
    AppendJoined(out, prod_segs_, den_.data(), den_.data() + den_.size());
    if (!single) out.push_back(Lit(")"));
  }

  void Print(Expr e) {
    Entry entry;
    entry.begin = static_cast<std::uint32_t>(segments_.size());
    entry.prec = PrintNode(e, segments_);
    entry.count = static_cast<std::uint32_t>(segments_.size()) - entry.begin;
    std::uint64_t length = 0;
    for (std::uint32_t i = entry.begin; i < entry.begin + entry.count; ++i) length += segments_[i].length;
    entry.capped = length > kMaxPrinted;
    entry.length = entry.capped ? kMaxPrinted + 3 : static_cast<std::uint32_t>(length);
    if (length <= kFlat && entry.count > 1) {
      // Short: its children are short too, so every segment is a literal;
      // store the text as one.
      char* text = Reserve(length);
      std::size_t at = 0;
      for (std::uint32_t i = entry.begin; i < entry.begin + entry.count; ++i) {
        std::memcpy(text + at, segments_[i].text, segments_[i].length);
        at += segments_[i].length;
      }
      segments_.resize(entry.begin);
      segments_.push_back(Lit(text, length));
      entry.count = 1;
    }
    entry.flat = !entry.capped && entry.count == 1 && segments_[entry.begin].text;
    index_.set(e, static_cast<std::uint32_t>(entries_.size()));
    entries_.push_back(entry);
  }

  // Appends P(e) to out; returns its precedence.
  int PrintNode(Expr e, std::vector<Segment>& out) {
    auto args = e.args();
    switch (e.kind()) {
      case Kind::kConstant: {
        auto [text, prec] = ConstantText(NumberOf(e));
        out.push_back(text);
        return prec;
      }
      case Kind::kSymbol:
        out.push_back(Lit(e.symbol_name()));
        return kPrecAtom;
      case Kind::kAdd: {
        add_segs_.clear();
        terms_.clear();
        bool has_constant = false, constant_negative = false;
        Segment constant{};
        for (const Expr& a : args) {
          if (a.is_constant()) {
            Number c = NumberOf(a);
            constant_negative = IsNegative(c);
            constant = ConstantText(AbsNumber(c)).first;
            has_constant = true;
          } else if (HasNegativeCoefficient(a)) {
            auto begin = static_cast<std::uint32_t>(add_segs_.size());
            Product(add_segs_, AbsNumber(NumberOf(a.args()[0])), a.args().subspan(1));
            terms_.push_back({begin, static_cast<std::uint32_t>(add_segs_.size()), true});
          } else {
            auto begin = static_cast<std::uint32_t>(add_segs_.size());
            add_segs_.push_back(Ref(a));
            terms_.push_back({begin, begin + 1, false});
          }
        }
        SortParts(add_segs_, terms_.data(), terms_.data() + terms_.size());
        if (has_constant) {
          auto begin = static_cast<std::uint32_t>(add_segs_.size());
          add_segs_.push_back(constant);
          terms_.push_back({begin, begin + 1, constant_negative});
        }
        for (std::size_t i = 0; i < terms_.size(); ++i) {
          if (i == 0) {
            if (terms_[i].negative) out.push_back(Lit("-"));
          } else {
            out.push_back(Lit(terms_[i].negative ? " - " : " + "));
          }
          out.insert(out.end(), add_segs_.begin() + terms_[i].begin, add_segs_.begin() + terms_[i].end);
        }
        return kPrecSum;
      }
      case Kind::kMul: {
        Number coef = HasCoefficient(e) ? NumberOf(args[0]) : ExactRational(1, 1);
        auto factors = HasCoefficient(e) ? args.subspan(1) : args;
        bool negative = IsNegative(coef);
        if (negative) out.push_back(Lit("-"));
        Product(out, AbsNumber(coef), factors);
        return negative ? kPrecSum : kPrecProduct;
      }
      case Kind::kPow: {
        int n = e.exponent();
        if (n < 0) out.push_back(Lit("1/"));
        Paren(out, args[0], kPrecAtom);
        if (n > 0) {
          out.push_back(Lit("^"));
          out.push_back(Integer(n));
          return kPrecPower;
        }
        if (n != -1) {
          out.push_back(Lit("^"));
          out.push_back(Integer(-std::int64_t{n}));
        }
        return kPrecProduct;
      }
      case Kind::kSin:
      case Kind::kCos:
      case Kind::kSqrt:
      case Kind::kAbs: {
        const char* name = e.kind() == Kind::kSin ? "sin(" : e.kind() == Kind::kCos ? "cos(" : e.kind() == Kind::kSqrt ? "sqrt(" : "abs(";
        out.push_back(Lit(std::string_view(name)));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(")"));
        return kPrecAtom;
      }
      case Kind::kLess:
        out.push_back(Lit("("));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(" < "));
        out.push_back(Ref(args[1]));
        out.push_back(Lit(")"));
        return kPrecAtom;
      case Kind::kSelect:
        out.push_back(Lit("select("));
        out.push_back(Ref(args[0]));
        out.push_back(Lit(", "));
        out.push_back(Ref(args[1]));
        out.push_back(Lit(", "));
        out.push_back(Ref(args[2]));
        out.push_back(Lit(")"));
        return kPrecAtom;
    }
    throw std::logic_error("symbolic: unknown node kind");
  }

  NodeMap<std::uint32_t> index_;  // node -> entries_ index
  std::vector<Entry> entries_;
  std::vector<Segment> segments_;
  std::vector<Segment> add_segs_, prod_segs_;  // operands being sorted
  std::vector<Part> terms_, num_, den_;
  Cursor cursor_a_{*this}, cursor_b_{*this};
  struct Pair {  // texts entered together in a comparison
    std::uint32_t node_a, node_b;
    std::size_t depth_a, depth_b;
    std::uint64_t serial_a, serial_b;
    std::uint64_t start;  // offset where both began
  };
  std::vector<Pair> pairs_;
  std::vector<Memo> memo_;
  std::size_t memo_count_ = 0;
  std::vector<std::unique_ptr<char[]>> arena_;  // numbers' text
  char* arena_next_ = nullptr;
  std::size_t arena_left_ = 0;
};

TextPrinter::TextPrinter() : impl_(std::make_unique<Impl>()) {}
TextPrinter::~TextPrinter() = default;
std::string TextPrinter::Text(Expr e) { return impl_->Text(e); }

}  // namespace detail

}  // namespace bipedgen::symbolic
