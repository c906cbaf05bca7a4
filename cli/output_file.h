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

// Flushes standard output (the tables the commands print) and throws OutputError if anything
// written to it was lost (a full disk, a closed pipe).
void flush_standard_output();

// The SIGINT/SIGTERM handler removes the temporary file of a write in progress, then lets the
// signal end the process as it would have. `isu` installs it once, in main.
void install_output_signal_cleanup();

}  // namespace isu
