// Writing results: every file is written to a temporary file in its own folder
// and renamed into place, so a failed run leaves earlier results untouched and
// never a half-written file; no output may replace an input.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace bipedgen::app {

class OutputSet {
 public:
  // inputs: files this run reads; writing over any of them is refused.
  OutputSet(std::filesystem::path dir, std::vector<std::filesystem::path> inputs);

  // Stages one file (relative to dir). Nothing touches the disk until Commit().
  void Add(const std::string& relative_path, std::string content);
  // Stages a file outside dir (a path as given), committed with the others.
  void AddFile(const std::filesystem::path& path, std::string content);

  // Writes every staged file in full to a temporary beside its target, and only
  // then renames them into place. Throws InputError, before writing anything,
  // if a target is an input (the same path once symbolic links and ".." are
  // resolved, or the same file through a hard link), a folder, or the target of
  // another staged file, and if a file cannot be written; the temporaries are
  // removed on failure.
  std::vector<std::filesystem::path> Commit();

  const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::pair<std::filesystem::path, std::string>> files_;
};

}  // namespace bipedgen::app
