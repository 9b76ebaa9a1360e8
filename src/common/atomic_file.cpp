#include "yamabico_rl/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace yamabico_rl {

namespace {

std::string errnoText(int err) { return std::string(std::strerror(err)); }

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write '" + path + "': " + what + ": " + errnoText(err));
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  if (path.empty()) throw std::runtime_error("cannot write a file: the path is empty");
  if (path.back() == '/') throw std::runtime_error("cannot write '" + path + "': the path names a directory");

  const std::string dir = directoryOf(path);
  std::string name = path + ".tmp.XXXXXX";
  std::vector<char> templ(name.begin(), name.end());
  templ.push_back('\0');
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) {
    const int err = errno;
    fail(path, "cannot create a temporary file in '" + dir + "'", err);
  }
  const std::string tmp(templ.data());

  auto abandon = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };

  // mkstemp creates the file 0600; give it the usual permissions a plain open() would (0666 & ~umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) abandon("cannot set permissions of '" + tmp + "'", errno);

  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write to '" + tmp + "' failed", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("fsync of '" + tmp + "' failed", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "close of '" + tmp + "' failed", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "rename from '" + tmp + "' failed", err);
  }
  // Make the rename durable; a failure here does not undo the (already visible) new content.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void makeDirectories(const std::string& dir) {
  std::string path;
  size_t pos = 0;
  while (pos <= dir.size()) {
    const size_t next = dir.find('/', pos);
    const size_t end = next == std::string::npos ? dir.size() : next;
    path = dir.substr(0, end);
    pos = end + 1;
    if (path.empty() || path.back() == '/') continue;  // the root, or a doubled slash
    if (mkdir(path.c_str(), 0755) == 0) continue;
    const int err = errno;
    struct stat st;
    if (err == EEXIST && stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) continue;
    throw std::runtime_error("cannot create directory '" + path + "': " +
                             (err == EEXIST ? std::string("it exists and is not a directory") : std::string(std::strerror(err))));
  }
}

}  // namespace yamabico_rl
