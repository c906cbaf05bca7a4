#pragma once
// The one place isu writes its outputs (docs/hardening.md, "Output paths"). What a path gets
// depends on what it names, after following symbolic links:
//   - "-": standard output, every write and the flush checked;
//   - a regular file, or a new name in an existing folder: a temporary file beside it, renamed
//     over it when complete, so a failed or interrupted run leaves the old file intact (its
//     permission bits are kept);
//   - a character device, a FIFO or a socket: opened and written directly, never replaced, so
//     `--out /dev/stdout` prints and a FIFO's reader gets the output;
//   - a symbolic link: its final target gets the rules above; the link stays a link;
//   - a directory, a block device, a missing or unwritable folder: refused (InputError, exit 2),
//     by check_output_path() before any computation.
// A write, flush or close that fails is an OutputError (exit 5), naming the path and the reason.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace isu {

// Refuses, as an InputError naming `option` and the path, an output path that cannot be written.
// Commands call it for every output before they compute anything.
void check_output_path(const std::string& path, const std::string& option);

// Refuses, as an InputError, a folder output (isu report --dir) that is not a folder, or that
// cannot be created because its nearest existing ancestor is not a writable folder.
void check_output_directory(const std::string& path, const std::string& option);

// Writes `contents` to `path` by the rules above. Throws InputError for a path that cannot be an
// output (checked again: the file system may have changed) and OutputError when writing fails.
void write_output(const std::string& path, std::string_view contents, const std::string& option = "");
// The same, taking the text over (a large output is not copied: a copy of a budget's or a
// simulation's megabytes is fresh pages, and a page fault costs microseconds here).
void write_output(const std::string& path, std::string&& contents, const std::string& option = "");
inline void write_output(const std::string& path, const char* contents, const std::string& option = "") {
  write_output(path, std::string_view(contents), option);
}

// A folder output (isu report --dir) built beside its target, as ".isu-tmp.PID", and renamed in
// by commit(): a run that fails midway leaves the old folder as it was. An existing target is replaced
// only if it is empty or an earlier report (it holds `marker`, or index.html and budget.json); any other
// folder is refused, so that `--dir .` or `--dir ~` is never removed. Folders left by a run that was
// killed (their PID no longer runs) are removed when the next one starts. Destroyed without commit(),
// the temporary folder is removed.
class StagedFolder {
 public:
  StagedFolder(const std::string& target, const std::string& option, const std::string& marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const std::filesystem::path& path() const { return temporary_; }
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  std::string option_;
  bool committed_ = false;
};

// Several outputs of one run, all written or none: every regular file is staged complete beside its
// target before any is renamed, so `--out A --spec-out B` with B unwritable leaves A as it was.
// (A device or FIFO, written through, cannot be taken back; it is written after the files are staged.)
struct OutputItem {
  std::string path;
  std::string contents;
  std::string option;
};
void write_outputs(const std::vector<OutputItem>& items);

// One named path of a command line: the option and its value.
struct NamedPath {
  std::string option;
  std::string path;
};
// Refuses (InputError, exit 2) two outputs that name the same file, device or standard output, and an
// output that names one of the inputs (it would replace the file being read). Links are followed.
void check_distinct_paths(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// Flushes standard output (the tables the commands print) and throws OutputError if anything
// written to it was lost (a full disk, a closed pipe).
// A closed pipe (EPIPE: a reader such as head that stopped) ends the process quietly by SIGPIPE's
// default action instead, as the standard tools end (status 141 in a shell).
void flush_standard_output();

// The SIGINT/SIGTERM handler removes the temporary file of a write in progress, then lets the
// signal end the process as it would have. `isu` installs it once, in main.
void install_output_signal_cleanup();

}  // namespace isu
