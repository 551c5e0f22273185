// Internal: the printer behind Expr::ToString, reusable across calls.
#pragma once

#include <memory>
#include <string>

#include <bipedgen/derive/symbolic/expr.h>

namespace bipedgen::symbolic::detail {

// Text(e) == e.ToString(). Sub-expressions printed once are remembered, so a
// caller printing many related expressions (Emit's denominators) pays for
// each shared node once. Cost is linear in the DAG, whatever the text length.
class TextPrinter {
 public:
  TextPrinter();
  ~TextPrinter();
  TextPrinter(const TextPrinter&) = delete;
  TextPrinter& operator=(const TextPrinter&) = delete;

  std::string Text(Expr e);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bipedgen::symbolic::detail
