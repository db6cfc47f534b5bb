#include "output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

namespace mu::host {
namespace {

// Where a path leads, as far as overwriting goes.
struct Identity {
  dev_t device;
  ino_t inode;
  bool regular;      // only a regular file loses its content when written over
  std::string name;  // a file not made yet: its name in the directory (device, inode); else empty
};

std::string directory_of(const std::string& path) {
  const std::string::size_type slash = path.rfind('/');
  if (slash == std::string::npos) {
    return ".";
  }
  return slash == 0U ? "/" : path.substr(0, slash);
}

// False for a path that leads nowhere: opening it reports why.
bool identify(const NamedFile& file, Identity& out) {
  struct stat status {};
  if (file.path == kStandardStream) {
    if (fstat(file.output ? STDOUT_FILENO : STDIN_FILENO, &status) != 0) {
      return false;
    }
    out = Identity{status.st_dev, status.st_ino, S_ISREG(status.st_mode), ""};
    return true;
  }
  if (stat(file.path.c_str(), &status) == 0) {
    out = Identity{status.st_dev, status.st_ino, S_ISREG(status.st_mode), ""};
    return true;
  }
  if (!file.output || stat(directory_of(file.path).c_str(), &status) != 0) {
    return false;
  }
  out = Identity{status.st_dev, status.st_ino, true, file.path.substr(file.path.rfind('/') + 1U)};
  return true;
}

bool same_file(const Identity& a, const Identity& b) {
  return a.regular && b.regular && a.device == b.device && a.inode == b.inode && a.name == b.name;
}

mode_t new_file_mode() {
  const mode_t mask = umask(0);
  static_cast<void>(umask(mask));
  return static_cast<mode_t>(0666U & ~mask);
}

// The link's target when the path is a symbolic link to a file; the path itself otherwise.
std::string followed(const std::string& path) {
  char* resolved = realpath(path.c_str(), nullptr);
  if (resolved == nullptr) {
    return path;
  }
  std::string target(resolved);
  std::free(resolved);
  return target;
}

}  // namespace

OutputFile::~OutputFile() {
  static_cast<void>(close());
  if (!temporary_.empty()) {
    static_cast<void>(unlink(temporary_.c_str()));
  }
}

bool OutputFile::open() {
  if (path_ == kStandardStream) {
    file_ = stdout;
    return true;
  }
  struct stat status {};
  const bool exists = stat(path_.c_str(), &status) == 0;
  if (exists && !S_ISREG(status.st_mode)) {
    file_ = std::fopen(path_.c_str(), "wb");
    return file_ != nullptr;
  }
  final_path_ = exists ? followed(path_) : path_;
  return open_temporary(exists ? static_cast<mode_t>(status.st_mode & 07777U) : new_file_mode());
}

// In the final name's directory, so that the rename cannot cross file systems.
bool OutputFile::open_temporary(mode_t mode) {
  std::string name = final_path_ + ".partial-XXXXXX";
  const int descriptor = mkstemp(name.data());
  if (descriptor < 0) {
    return false;
  }
  temporary_ = name;
  if (fchmod(descriptor, mode) == 0) {
    file_ = fdopen(descriptor, "wb");
  }
  if (file_ == nullptr) {
    const int error = errno;
    static_cast<void>(::close(descriptor));
    errno = error;
  }
  return file_ != nullptr;
}

bool OutputFile::commit() {
  if (!close()) {
    return false;
  }
  if (temporary_.empty()) {
    return true;
  }
  if (std::rename(temporary_.c_str(), final_path_.c_str()) != 0) {
    return false;
  }
  temporary_.clear();
  return true;
}

// Standard output stays open: only flushed.
bool OutputFile::close() {
  std::FILE* file = file_;
  file_ = nullptr;
  if (file == nullptr) {
    return true;
  }
  return file == stdout ? std::fflush(file) == 0 : std::fclose(file) == 0;
}

std::string find_overwritten_file(const std::vector<NamedFile>& files) {
  for (std::size_t i = 0; i < files.size(); ++i) {
    Identity output{};
    if (!files[i].output || !identify(files[i], output)) {
      continue;
    }
    for (std::size_t j = 0; j < files.size(); ++j) {
      Identity other{};
      const bool earlier_or_input = !files[j].output || j < i;
      if (j != i && earlier_or_input && identify(files[j], other) && same_file(output, other)) {
        return files[i].option + " '" + files[i].path + "' is the same file as " + files[j].option + " '" +
               files[j].path + "': refusing to overwrite it";
      }
    }
  }
  return "";
}

}  // namespace mu::host
