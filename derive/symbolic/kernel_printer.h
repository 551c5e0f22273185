// Printing a scheduled kernel as C++ text, and the text helpers the
// emitter's manifest shares: JSON strings, integers, the banner and digest.
// Internal to derive/symbolic (kernel.h is the interface).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/derive/symbolic/kernel_program.h>
#include <bipedgen/derive/symbolic/kernel_writer.h>

namespace bipedgen::symbolic::internal {

std::string ElementName(const KernelArgument& arg, std::size_t i);
void AppendInt(std::string& out, long long v);
void AppendHex16(char* out, std::uint64_t v);
// s as a JSON string, quotes included (the same escapes are valid C++).
void AppendJson(std::string& out, std::string_view s);

// The two parts of the kernels' header (KernelMathHeader, kernel.cc): the
// math macros with the scalar sine and cosine batch (kernel_printer.cc), then
// the batch kernels' vector helpers with the vector sine and cosine
// (kernel_batch.cc), each for the kernels' scalar type.
std::string MathPrologue(ScalarType scalar);
std::string BatchPrologue(ScalarType scalar);

// Appends the banner with a placeholder digest; returns where the digest's
// 16 hex digits are, to be filled by PatchDigest once the body follows.
std::size_t AppendBanner(std::string& out, const KernelSpec& spec);
// Fills the digest of the text after body_begin; returns it.
std::uint64_t PatchDigest(std::string& out, std::size_t digest_at, std::size_t body_begin);
// The same with the digest fed as the text was written (to its end now).
std::uint64_t PatchDigest(std::string& out, std::size_t digest_at, RunningDigest& digest);
void AppendSignature(std::string& out, const KernelSpec& spec, std::string_view scalar);
// The length of the instruction and output lines AppendBody writes (exact;
// the few other lines are bounded by the slack callers add).
std::size_t BodyLength(const KernelSpec& spec, const CompactProgram& program, bool tmpl, std::string_view indent);
void AppendBody(std::string& text, const KernelSpec& spec, const CompactProgram& program, bool tmpl,
                std::string_view indent, RunningDigest* digest = nullptr);
void AppendDeclarations(std::string& out, const KernelSpec& spec, const CompactProgram& program);
// The batch entry point (kernel_batch.cc): its declaration with the layout
// comment for the header, and its definition for the source (after the
// per-sample kernel, which its scalar fallback calls).
void AppendBatchSignature(std::string& out, const KernelSpec& spec);
void AppendBatchDeclaration(std::string& out, const KernelSpec& spec);
// The exact length of what AppendBatchSource writes (for reserving).
std::size_t BatchSourceLength(const KernelSpec& spec, const CompactProgram& program);
void AppendBatchSource(std::string& out, const KernelSpec& spec, const CompactProgram& program,
                       RunningDigest* digest = nullptr);
std::vector<std::string> NamespaceParts(std::string_view ns);

}  // namespace bipedgen::symbolic::internal
