// Writing results: a failed run leaves earlier results untouched and never a
// half-written file, a run's results are one set, and no output may replace
// an input (docs/errors.md, docs/reliability.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace bipedgen::app {

// What a run's files do to the folder they go to.
enum class OutputFolder {
  // They join the folder's other files, each renamed into place in turn
  // (simulate's sim.* beside the run it replays, a report of a run).
  kAddFiles,
  // The folder becomes this run's (analyze, optimize, derive, report of its
  // own analysis): every file is written into a fresh temporary folder beside
  // it, the old folder's other files are moved across except the files of
  // another run (solver.json, trajectory.*, margins.csv, sim.*, ... that this
  // run does not write; an input is always kept), then the old folder is
  // renamed aside, the new one renamed into place, and the old removed. A
  // folder that is or holds the working directory is not swapped (the shell
  // would be left in a removed folder): its files are added instead.
  kReplaceRun,
};

class OutputSet {
 public:
  // inputs: files this run reads; writing over any of them is refused.
  OutputSet(std::filesystem::path dir, std::vector<std::filesystem::path> inputs,
            OutputFolder folder = OutputFolder::kAddFiles);

  // Stages one file (relative to dir). Nothing touches the disk until Commit().
  void Add(const std::string& relative_path, std::string content);
  // Stages a file outside dir (a path as given), committed with the others.
  void AddFile(const std::filesystem::path& path, std::string content);

  // Checks every target, then writes every staged file in full before any of
  // them replaces anything. Throws InputError, before writing anything, if a
  // target is an input (the same path once symbolic links and ".." are
  // resolved, or the same file through a hard link), a folder, or the target of
  // another staged file; and if a file cannot be written, or another run holds
  // the folder's lock. Everything temporary is removed on failure.
  //
  // With files in dir, the run takes an advisory lock (flock on
  // .<folder>.lock beside the folder) for the commit: a second run into the
  // same folder is refused while the first writes. Under the lock it removes
  // the temporaries (*.tmp.<pid>, .<folder>.tmp.<pid>, .<folder>.old.<pid>) of
  // processes that are gone.
  std::vector<std::filesystem::path> Commit();

  const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  struct File {
    std::filesystem::path target;
    std::string content;
    bool in_dir;  // added with Add(): dir_ / a relative path
  };

  void Check() const;
  std::vector<std::filesystem::path> CommitFiles();
  std::vector<std::filesystem::path> CommitFolder();
  bool CanSwap() const;

  std::filesystem::path dir_;
  std::vector<std::filesystem::path> inputs_;
  OutputFolder folder_;
  std::vector<File> files_;
};

}  // namespace bipedgen::app
