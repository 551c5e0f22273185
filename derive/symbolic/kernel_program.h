// The kernel's schedule in the compact form the scheduler builds and the C++
// printer reads: instructions over packed operand codes. Internal to
// derive/symbolic (kernel.h is the interface).
#pragma once

#include <cstdint>
#include <vector>

#include <bipedgen/derive/symbolic/kernel.h>

namespace bipedgen::symbolic::internal {


// A value in the schedule: a temporary, an input element or a constant,
// packed in 32 bits (kind in the top two bits, then an index: the
// instruction, the input table entry or the constant table entry).
using Code = std::uint32_t;
constexpr Code kKindShift = 30;
constexpr Code kTemporaryCode = 0u << kKindShift;
constexpr Code kInputCode = 1u << kKindShift;
constexpr Code kConstantCode = 2u << kKindShift;
constexpr Code kIndexMask = (1u << kKindShift) - 1;
constexpr Code kNone = 0xffffffffu;  // an unused operand slot
constexpr Code kUnset = 0xfffffffeu;

constexpr Code CodeKind(Code c) { return c >> kKindShift; }
constexpr std::uint32_t CodeIndex(Code c) { return c & kIndexMask; }
constexpr bool IsTemporary(Code c) { return c != kNone && c != kUnset && CodeKind(c) == 0; }

struct InputElement {
  int argument;
  int element;
};

// The schedule in compact form (16 bytes an instruction).
struct Instr {
  Code a, b, c;
  OpCode op;
};

struct CompactProgram {
  std::vector<Instr> instructions;  // live, numbered in program order
  std::vector<Code> outputs;
  std::vector<double> constants;
  std::vector<InputElement> inputs;
  std::vector<Division> divisions;
  OpCounts ops;
};

// Ranks the spec's DAG, lowers it to instructions with common
// sub-expressions shared, and collects the divisions. Throws
// std::invalid_argument for a malformed spec.
CompactProgram ScheduleCompact(const KernelSpec& spec);

// The most temporaries live at once (Program::max_live).
int MaxLive(const CompactProgram& p);

// A packed code as the interface's operand.
Operand ToOperand(const CompactProgram& p, Code c);

}  // namespace bipedgen::symbolic::internal
