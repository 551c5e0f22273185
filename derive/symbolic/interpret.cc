// Running a schedule in double precision: the reference the emitted C++ is
// tested against.
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <bipedgen/derive/symbolic/kernel.h>

namespace bipedgen::symbolic {

std::vector<double> Interpret(const Program& program, std::span<const std::vector<double>> arguments) {
  if (arguments.size() != program.argument_sizes.size()) {
    throw std::invalid_argument(fmt::format("Interpret: expected {} arguments, got {}",
                                            program.argument_sizes.size(), arguments.size()));
  }
  for (std::size_t a = 0; a < arguments.size(); ++a) {
    if (static_cast<int>(arguments[a].size()) != program.argument_sizes[a]) {
      throw std::invalid_argument(fmt::format("Interpret: argument {} expected {} values, got {}", a,
                                              program.argument_sizes[a], arguments[a].size()));
    }
  }
  std::vector<double> t(program.instructions.size());
  auto get = [&](const Operand& o) {
    switch (o.kind) {
      case Operand::Kind::kTemporary: return t[static_cast<std::size_t>(o.index)];
      case Operand::Kind::kInput:
        return arguments[static_cast<std::size_t>(o.index)][static_cast<std::size_t>(o.element)];
      case Operand::Kind::kConstant: return o.value;
    }
    return 0.0;
  };
  for (const Instruction& in : program.instructions) {
    double a = get(in.operands[0]), b = get(in.operands[1]), c = get(in.operands[2]);
    double r = 0.0;
    switch (in.op) {
      case OpCode::kAdd: r = a + b; break;
      case OpCode::kSub: r = a - b; break;
      case OpCode::kMul: r = a * b; break;
      case OpCode::kDiv: r = a / b; break;
      case OpCode::kNeg: r = -a; break;
      case OpCode::kSin: r = std::sin(a); break;
      case OpCode::kCos: r = std::cos(a); break;
      case OpCode::kSqrt: r = std::sqrt(a); break;
      case OpCode::kAbs: r = std::abs(a); break;
      case OpCode::kLess: r = a < b ? 1.0 : 0.0; break;
      case OpCode::kSelect: r = a != 0.0 ? b : c; break;
    }
    t[static_cast<std::size_t>(in.result)] = r;
  }
  std::vector<double> out;
  out.reserve(program.outputs.size());
  for (const Operand& o : program.outputs) out.push_back(get(o));
  return out;
}

}  // namespace bipedgen::symbolic
