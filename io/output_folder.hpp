// An output folder replaced as a whole. Every file is written into a hidden temporary sibling
// (".NAME.tmp-PID"); commit() puts it in place in one rename (an atomic exchange with the old
// folder where one exists, renameat2 RENAME_EXCHANGE), so a reader, or a run killed at any point,
// sees either the old complete set or the new complete set. Temporaries left by killed runs (their
// process gone) are removed the next time the same target is written.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace beamgrasp::io {

class OutputFolder {
 public:
  // `kinds`: the files that mark a folder as this command's output (e.g. {"model.json"}). An
  // existing `target` is replaced only when it is a folder holding one of them, or an empty folder;
  // otherwise (a file, another kind of folder, an empty path, '/') InputError, before any work.
  OutputFolder(const std::filesystem::path& target, std::vector<std::string> kinds);
  ~OutputFolder();  // not committed: the temporary is removed, the target left as it was
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return tmp_; }        // write here
  const std::filesystem::path& target() const { return target_; }  // where it lands
  void commit();

  // The checks of the constructor alone (for a command that validates --out before long work).
  // Returns the normalised absolute target.
  static std::filesystem::path check_target(const std::filesystem::path& target, const std::vector<std::string>& kinds);

 private:
  std::filesystem::path target_, tmp_;
  bool committed_ = false;
};

// Removes ".NAME.tmp-PID" and ".NAME.old-PID" siblings of `target` whose process is gone.
void remove_stale_temporaries(const std::filesystem::path& target);

// Checks that `file` can be written as an output file: not empty, not a folder. InputError else.
void check_output_file(const std::filesystem::path& file);

}  // namespace beamgrasp::io
