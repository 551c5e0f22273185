#include "app/output_files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "model/input_error.h"

namespace bipedgen::app {
namespace fs = std::filesystem;

namespace {

fs::path Normalised(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

[[noreturn]] void FailWrite(const fs::path& p, const std::string& what, int err) {
  throw InputError({.what = what,
                    .where = p.string(),
                    .expected = "a writable output folder",
                    .got = std::strerror(err),
                    .hint = "choose another folder with --out"});
}

}  // namespace

OutputSet::OutputSet(fs::path dir, std::vector<fs::path> inputs) : dir_(std::move(dir)) {
  for (const fs::path& p : inputs) inputs_.push_back(Normalised(p));
}

void OutputSet::Add(const std::string& relative_path, std::string content) {
  files_.emplace_back(dir_ / relative_path, std::move(content));
}

void OutputSet::AddFile(const fs::path& path, std::string content) { files_.emplace_back(path, std::move(content)); }

std::vector<fs::path> OutputSet::Commit() {
  std::vector<fs::path> targets;
  for (const auto& [target, content] : files_) {
    const fs::path t = Normalised(target);
    for (const fs::path& in : inputs_) {
      std::error_code ec;
      if (t == in || fs::equivalent(t, in, ec))
        throw InputError({.what = "refusing to overwrite an input file",
                          .where = target.string(),
                          .expected = "an output path different from every input",
                          .got = "the same file as input " + in.string(),
                          .hint = "choose another output path (--out, --compare-paper, --export-mjcf)"});
    }
    for (const fs::path& other : targets)
      if (t == other)
        throw InputError({.what = "two outputs to one file",
                          .where = target.string(),
                          .expected = "a path of its own for each output",
                          .got = "the path of another output of this run",
                          .hint = "give --compare-paper (or --export-mjcf) a path outside the --out folder's files"});
    targets.push_back(t);
    // A rename cannot replace a folder; found late, the files renamed before
    // it would be left from a failed run.
    std::error_code ec;
    if (fs::is_directory(target, ec))
      throw InputError({.what = "cannot replace a folder with an output file",
                        .where = target.string(),
                        .expected = "a file or nothing at the output's path",
                        .got = "a folder",
                        .hint = "remove or rename the folder, or choose another folder with --out"});
  }
  // Stage every file first; only when all are written do the renames start.
  std::vector<fs::path> temps;
  auto cleanup = [&temps] {
    for (const fs::path& t : temps) {
      std::error_code ec;
      fs::remove(t, ec);
    }
  };
  try {
    for (const auto& [target, content] : files_) {
      std::error_code ec;
      if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
      if (ec) FailWrite(target.parent_path(), "cannot create the output folder", ec.value());
      fs::path tmp = target;
      tmp += ".tmp." + std::to_string(::getpid());
      std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
      if (!os) FailWrite(tmp, "cannot create a temporary output file", errno);
      temps.push_back(tmp);
      os.write(content.data(), static_cast<std::streamsize>(content.size()));
      os.flush();
      if (!os) FailWrite(tmp, "cannot write a temporary output file", errno);
    }
    std::vector<fs::path> written;
    for (std::size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      fs::rename(temps[i], files_[i].first, ec);
      if (ec) FailWrite(files_[i].first, "cannot move the output file into place", ec.value());
      written.push_back(files_[i].first);
    }
    temps.clear();
    return written;
  } catch (...) {
    cleanup();
    throw;
  }
}

}  // namespace bipedgen::app
