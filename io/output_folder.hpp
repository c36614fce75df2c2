// Outputs that never lose a user's files. An output folder is written into a hidden temporary
// sibling (".NAME.tmp-PID-XXXXXX", made exclusively by mkdtemp and marked as ours inside) and put in
// place by commit() in one rename: an atomic exchange with the old folder where one exists
// (renameat2 RENAME_EXCHANGE), so a reader, or a run killed at any point, sees either the old
// complete set or the new one. A single output file goes the same way through a temporary made by
// mkstemp (O_CREAT | O_EXCL: a planted symbolic link is never followed). Temporaries left by killed
// runs (their process gone) are removed the next time the same target is written, and only those:
// a folder is removed only when it carries our marker, a file only when its name is exactly ours.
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
  // `inputs`: what the command reads; a target that is one of them or holds one is refused too.
  OutputFolder(const std::filesystem::path& target, std::vector<std::string> kinds,
               const std::vector<std::filesystem::path>& inputs = {});
  ~OutputFolder();  // not committed: the temporary is removed, the target left as it was
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return tmp_; }        // write here
  const std::filesystem::path& target() const { return target_; }  // where it lands
  // Puts the folder in place. Another writer that put a folder there in the meantime is replaced
  // (the exchange is retried); anything else found there is refused with InputError.
  void commit();

  // The checks of the constructor alone (for a command that validates --out before long work).
  // Returns the normalised absolute target.
  static std::filesystem::path check_target(const std::filesystem::path& target, const std::vector<std::string>& kinds,
                                            const std::vector<std::filesystem::path>& inputs = {});

 private:
  std::vector<std::string> kinds_;
  std::filesystem::path target_, tmp_;
  bool committed_ = false;
};

// `inner` is `outer` or lies below it, once both are made absolute and their links resolved.
bool lies_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

// Removes the temporaries that earlier runs of beamgrasp left beside `target` (".NAME.tmp-PID-XXXXXX"
// folders holding our marker, or files of exactly that name) whose process is gone. Nothing else.
void remove_stale_temporaries(const std::filesystem::path& target);

// Checks that `file` can be written as an output file: not empty, not a folder, not a link or
// another file that is not a regular one (a device, a FIFO), not one of `inputs`, in a folder that
// exists or can be made and is writable. InputError else.
void check_output_file(const std::filesystem::path& file, const std::vector<std::filesystem::path>& inputs = {});

// Writes `bytes` to `file` through a temporary made exclusively in the same folder, then renames it
// into place; every failure (a full disk among them) is an InputError naming `file` and the reason.
void write_file_atomically(const std::filesystem::path& file, const std::string& bytes);

// `p` as a user should read it: a path inside an output folder's temporary is named by where it
// will land (the temporary is an implementation detail).
std::string shown_path(const std::filesystem::path& p);

}  // namespace beamgrasp::io
