#include <bipedgen/app/output_files.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <system_error>

#include <bipedgen/model/input_error.h>

namespace bipedgen::app {
namespace fs = std::filesystem;

namespace {

// The files of a run's folder that a run of another kind leaves stale: an
// analyze into a folder holding an optimize result must not keep its
// solver.json, nor a new plan an old simulation or report of it.
const std::set<std::string> kRunFiles = {
    "inputs.json",     "analysis.csv", "analysis.json", "analysis_unbalanced.csv", "trajectory.csv",
    "trajectory.json", "margins.csv",  "solver.json",   "sim.csv",                 "sim.json",
    "report.html",     "robot_trajectory.csv",
};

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

std::string Pid() { return std::to_string(::getpid()); }

// ".<name><suffix>", built by appending: GCC 12's -Wrestrict misfires on
// "." + std::string at -O2.
std::string Hidden(const std::string& name, std::string_view suffix) {
  std::string s = ".";
  s += name;
  s += suffix;
  return s;
}

// The pid a temporary's name ends in ("<name>.tmp.<pid>"), if it is one of
// `marks` followed by digits only.
std::optional<long> TemporaryPid(const std::string& name, std::initializer_list<std::string_view> marks) {
  for (const std::string_view mark : marks) {
    const std::size_t at = name.rfind(mark);
    if (at == std::string::npos) continue;
    const std::string digits = name.substr(at + mark.size());
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    return std::stol(digits);
  }
  return std::nullopt;
}

bool ProcessGone(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// The advisory lock of a folder, held while the object lives.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) {
    const fs::path lock = folder.parent_path() / Hidden(folder.filename().string(), ".lock");
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) FailWrite(lock, "cannot create the output folder's lock file", errno);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd_);
      if (err != EWOULDBLOCK) FailWrite(lock, "cannot create the output folder's lock file", err);
      throw InputError({.what = "another run is writing the output folder",
                        .where = folder.string(),
                        .expected = "the output folder to this run alone",
                        .got = "its lock " + lock.string() + " held by another process",
                        .hint = "wait for the other run to finish, or choose another folder with --out"});
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Under the lock: what runs that died left, beside the folder and in it.
void RemoveStaleTemporaries(const fs::path& folder) {
  std::error_code ec;
  const std::string name = folder.filename().string();
  const std::string tmp_mark = Hidden(name, ".tmp."), old_mark = Hidden(name, ".old.");
  for (const auto& e : fs::directory_iterator(folder.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (!n.starts_with(tmp_mark) && !n.starts_with(old_mark)) continue;
    const std::optional<long> pid = TemporaryPid(n, {tmp_mark, old_mark});
    if (pid && ProcessGone(*pid)) fs::remove_all(e.path(), ec);
  }
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::optional<long> pid = TemporaryPid(e.path().filename().string(), {".tmp."});
    if (pid && ProcessGone(*pid) && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
}

void WriteWhole(const fs::path& path, const std::string& content) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) FailWrite(path, "cannot create a temporary output file", errno);
  os.write(content.data(), static_cast<std::streamsize>(content.size()));
  os.flush();
  if (!os) FailWrite(path, "cannot write a temporary output file", errno);
}

// The content in a temporary beside target (its folder made if need be), to
// be renamed onto it; the temporary is listed in temps before it is written,
// so that a failed write is cleaned up too.
void WriteBeside(const fs::path& target, const std::string& content, std::vector<fs::path>& temps) {
  std::error_code ec;
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
  if (ec) FailWrite(target.parent_path(), "cannot create the output folder", ec.value());
  fs::path tmp = target;
  tmp += ".tmp." + Pid();
  temps.push_back(tmp);
  WriteWhole(tmp, content);
}

}  // namespace

OutputSet::OutputSet(fs::path dir, std::vector<fs::path> inputs, OutputFolder folder)
    : dir_(std::move(dir)), folder_(folder) {
  for (const fs::path& p : inputs) inputs_.push_back(Normalised(p));
}

void OutputSet::Add(const std::string& relative_path, std::string content) {
  files_.push_back({dir_ / relative_path, std::move(content), true});
}

void OutputSet::AddFile(const fs::path& path, std::string content) {
  files_.push_back({path, std::move(content), false});
}

void OutputSet::Check() const {
  std::vector<fs::path> targets;
  for (const File& f : files_) {
    const fs::path& target = f.target;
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
}

std::vector<fs::path> OutputSet::Commit() {
  Check();
  const bool in_dir = std::any_of(files_.begin(), files_.end(), [](const File& f) { return f.in_dir; });
  std::optional<FolderLock> lock;
  if (in_dir) {
    const fs::path folder = Normalised(dir_);
    std::error_code ec;
    if (folder.has_parent_path() && folder.parent_path() != folder) {
      fs::create_directories(folder.parent_path(), ec);
      if (ec) FailWrite(folder.parent_path(), "cannot create the output folder", ec.value());
      lock.emplace(folder);
      RemoveStaleTemporaries(folder);
    }
  }
  return folder_ == OutputFolder::kReplaceRun && CanSwap() ? CommitFolder() : CommitFiles();
}

bool OutputSet::CanSwap() const {
  const fs::path folder = Normalised(dir_);
  if (!folder.has_parent_path() || folder.parent_path() == folder) return false;  // the root
  std::error_code ec;
  const fs::path cwd = Normalised(fs::current_path(ec));
  if (ec) return false;
  const fs::path rel = cwd.lexically_relative(folder);
  if (!rel.empty() && *rel.begin() != "..") return false;  // the working directory is in it
  for (const File& f : files_)
    if (f.in_dir && f.target.lexically_relative(dir_).has_parent_path()) return false;  // flat names only
  return true;
}

// Each file to a temporary beside it, then every one renamed into place.
std::vector<fs::path> OutputSet::CommitFiles() {
  std::vector<fs::path> temps;
  auto cleanup = [&temps] {
    for (const fs::path& t : temps) {
      std::error_code ec;
      fs::remove(t, ec);
    }
  };
  try {
    for (const File& f : files_) WriteBeside(f.target, f.content, temps);
    std::vector<fs::path> written;
    for (std::size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      fs::rename(temps[i], files_[i].target, ec);
      if (ec) FailWrite(files_[i].target, "cannot move the output file into place", ec.value());
      written.push_back(files_[i].target);
    }
    temps.clear();
    return written;
  } catch (...) {
    cleanup();
    throw;
  }
}

// The folder's new contents in a temporary folder beside it, swapped in whole.
std::vector<fs::path> OutputSet::CommitFolder() {
  const fs::path folder = Normalised(dir_);
  const fs::path parent = folder.parent_path();
  const std::string name = folder.filename().string();
  const fs::path fresh = parent / Hidden(name, ".tmp." + Pid());
  const fs::path old = parent / Hidden(name, ".old." + Pid());
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    FailWrite(dir_, "cannot create the output folder", ENOTDIR);  // a file in the folder's place
  fs::remove_all(fresh, ec);
  fs::remove_all(old, ec);

  std::vector<fs::path> temps;         // of the files outside the folder
  std::vector<std::string> carried;    // the old folder's files moved into the fresh one
  bool swapped = false;
  auto cleanup = [&] {
    std::error_code e;
    if (!swapped)
      for (const std::string& n : carried) fs::rename(fresh / n, folder / n, e);
    fs::remove_all(fresh, e);
    for (const fs::path& t : temps) fs::remove(t, e);
  };
  try {
    if (!fs::create_directory(fresh, ec) || ec)
      FailWrite(fresh, "cannot create a temporary output folder", ec ? ec.value() : EEXIST);
    std::set<std::string> writes;
    for (const File& f : files_) {
      if (f.in_dir) {
        const std::string n = f.target.filename().string();
        writes.insert(n);
        WriteWhole(fresh / n, f.content);
      } else {
        WriteBeside(f.target, f.content, temps);
      }
    }
    const bool existed = fs::is_directory(folder, ec);
    if (existed) {
      // What the folder holds besides this run's files and another run's
      // stays; an input always does.
      std::vector<std::string> keep;
      for (const auto& e : fs::directory_iterator(folder, ec)) {
        const std::string n = e.path().filename().string();
        if (writes.contains(n)) continue;
        const fs::path p = Normalised(e.path());
        const bool input = std::find(inputs_.begin(), inputs_.end(), p) != inputs_.end();
        if (!input && (kRunFiles.contains(n) || TemporaryPid(n, {".tmp."}))) continue;
        keep.push_back(n);
      }
      if (ec) FailWrite(folder, "cannot swap the output folder into place", ec.value());
      for (const std::string& n : keep) {
        fs::rename(folder / n, fresh / n, ec);
        if (ec) FailWrite(folder / n, "cannot swap the output folder into place", ec.value());
        carried.push_back(n);
      }
      fs::rename(folder, old, ec);
      if (ec) FailWrite(folder, "cannot swap the output folder into place", ec.value());
    }
    fs::rename(fresh, folder, ec);
    if (ec) {
      const int err = ec.value();
      if (existed) fs::rename(old, folder, ec);
      FailWrite(folder, "cannot swap the output folder into place", err);
    }
    swapped = true;
    fs::remove_all(old, ec);
    std::vector<fs::path> written;
    std::size_t t = 0;
    for (const File& f : files_) {
      if (!f.in_dir) {
        fs::rename(temps[t++], f.target, ec);
        if (ec) FailWrite(f.target, "cannot move the output file into place", ec.value());
      }
      written.push_back(f.target);
    }
    temps.clear();
    return written;
  } catch (...) {
    cleanup();
    throw;
  }
}

}  // namespace bipedgen::app
