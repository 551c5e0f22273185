// Reading an input file whole, for every reader of outside files (the robot's
// URDF and role map, the gait, a run's folder): only a regular file is read,
// and only up to a size limit, so a device (/dev/zero), a FIFO (which would
// block) or a runaway file is refused instead of read until memory runs out.
// The readers turn the outcome into their own messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace bipedgen {

enum class FileProblem {
  kNone,        // read: text holds the contents
  kMissing,     // no such file (or a path component that is not a folder)
  kDirectory,   // a folder
  kSpecial,     // a device, FIFO or socket
  kTooLarge,    // more than max_bytes
  kUnreadable,  // it could not be opened or read (permissions, an I/O error)
};

struct FileText {
  FileProblem problem = FileProblem::kNone;
  std::string text;
  std::string detail;       // kUnreadable: the system's reason; kSpecial: which kind
  std::uintmax_t size = 0;  // kTooLarge: the size found (at least max_bytes + 1)
};

// A run's folder's files (report --from, simulate --from): analysis.csv of a
// long recording oversampled is tens of MB.
constexpr std::size_t kMaxRunFileBytes = std::size_t{1} << 30;

// Opens the path without blocking (a FIFO opens at once), checks that what it
// opened is a regular file of at most max_bytes, and reads it.
FileText ReadRegularFile(const std::string& path, std::size_t max_bytes);

// "a directory", "a special file (a FIFO)", "12345678 bytes": the got of a
// message for a problem.
std::string DescribeFileProblem(const FileText& f);

// "64 MiB": a size limit for messages.
std::string DescribeSize(std::uintmax_t bytes);

}  // namespace bipedgen
