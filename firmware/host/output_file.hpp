#pragma once
// The files mu_ecu writes, and the check that none of them is a file it reads or another output.
//
// An output goes to a temporary file beside its final name and is renamed over it only once the run has
// succeeded, so a failed run never leaves a half-written file under that name (nor truncates a file that
// was there). "-" is standard output; an existing file that is not a regular file (/dev/null, a FIFO) is
// written in place, as a temporary beside a device would replace the device.

#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace mu::host {

// The name standard input or output is given on the command line.
inline constexpr const char* kStandardStream = "-";

class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {}
  // Removes the temporary file unless commit() put it in place.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // False with errno set when the file cannot be created.
  bool open();
  std::FILE* get() const { return file_; }
  // Flushes, closes and renames the temporary over the final name; false with errno set on failure.
  bool commit();

 private:
  bool open_temporary(mode_t mode);
  bool close();

  std::string path_;
  std::string final_path_;  // path_ with a symbolic link followed, so that the link's target is replaced
  std::string temporary_;   // empty when writing in place
  std::FILE* file_ = nullptr;
};

// A file named on the command line: `option` names it in messages.
struct NamedFile {
  std::string option;
  std::string path;
  bool output;
};

// Empty when no output is also another of the files (the same device and inode, whatever links lead
// there, or the same name in the same directory for a file not made yet); otherwise the refusal, naming
// both. Standard input and output take part as the files they are open on.
std::string find_overwritten_file(const std::vector<NamedFile>& files);

}  // namespace mu::host
