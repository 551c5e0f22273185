#include <bipedgen/model/input_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

namespace bipedgen {

FileText ReadRegularFile(const std::string& path, std::size_t max_bytes) {
  FileText f;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    f.problem = err == ENOENT || err == ENOTDIR ? FileProblem::kMissing : FileProblem::kUnreadable;
    f.detail = std::strerror(err);
    return f;
  }
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close_fd{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    f.problem = FileProblem::kUnreadable;
    f.detail = std::strerror(errno);
    return f;
  }
  if (S_ISDIR(st.st_mode)) {
    f.problem = FileProblem::kDirectory;
    return f;
  }
  if (!S_ISREG(st.st_mode)) {
    f.problem = FileProblem::kSpecial;
    f.detail = S_ISFIFO(st.st_mode)   ? "a FIFO"
               : S_ISSOCK(st.st_mode) ? "a socket"
               : S_ISCHR(st.st_mode)  ? "a character device"
               : S_ISBLK(st.st_mode)  ? "a block device"
                                      : "not a regular file";
    return f;
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    f.problem = FileProblem::kTooLarge;
    f.size = static_cast<std::uintmax_t>(st.st_size);
    return f;
  }
  // The size stat gives may be 0 (procfs) or grow while reading: read up to
  // one byte past the limit.
  std::string text;
  std::size_t used = 0;
  text.resize(st.st_size > 0 ? static_cast<std::size_t>(st.st_size) + 1 : 4096);
  for (;;) {
    if (used == text.size()) text.resize(std::min(text.size() * 2, max_bytes + 1));
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      f.problem = FileProblem::kUnreadable;
      f.detail = std::strerror(errno);
      return f;
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
    if (used > max_bytes) {
      f.problem = FileProblem::kTooLarge;
      f.size = used;
      return f;
    }
  }
  text.resize(used);
  f.text = std::move(text);
  return f;
}

std::string DescribeSize(std::uintmax_t bytes) {
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return fmt::format("{} MiB", bytes >> 20);
  if (bytes >= (1u << 10) && bytes % (1u << 10) == 0) return fmt::format("{} KiB", bytes >> 10);
  return fmt::format("{} bytes", bytes);
}

std::string DescribeFileProblem(const FileText& f) {
  switch (f.problem) {
    case FileProblem::kNone:
      return "a readable file";
    case FileProblem::kMissing:
      return "no such file";
    case FileProblem::kDirectory:
      return "a directory";
    case FileProblem::kSpecial:
      return fmt::format("a special file ({})", f.detail);
    case FileProblem::kTooLarge:
      return fmt::format("{} bytes or more", f.size);
    case FileProblem::kUnreadable:
      return f.detail;
  }
  return "?";
}

}  // namespace bipedgen
