#include "yamabico_rl/base/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace yamabico_rl {
namespace base {
namespace {

bool baudConstant(int baud, speed_t& out) {
  switch (baud) {
    case 9600: out = B9600; return true;
    case 19200: out = B19200; return true;
    case 38400: out = B38400; return true;
    case 57600: out = B57600; return true;
    case 115200: out = B115200; return true;
    case 230400: out = B230400; return true;
    case 460800: out = B460800; return true;
    case 921600: out = B921600; return true;
    default: return false;
  }
}

std::string sysError(const std::string& what) { return what + ": " + std::strerror(errno); }

void setError(std::string* error, const std::string& msg) {
  if (error) *error = msg;
}

int msTimeout(double seconds) {
  if (!(seconds > 0.0)) return 0;
  return static_cast<int>(std::min(std::ceil(seconds * 1000.0), 3600.0 * 1000.0));
}

}  // namespace

bool baudSupported(int baud) {
  speed_t s;
  return baudConstant(baud, s);
}

bool configureRaw(int fd, int baud, std::string* error) {
  speed_t speed;
  if (!baudConstant(baud, speed)) {
    setError(error, "unsupported baud rate " + std::to_string(baud));
    return false;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    setError(error, sysError("tcgetattr"));
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0) {
    setError(error, sysError("cfsetspeed"));
    return false;
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    setError(error, sysError("tcsetattr"));
    return false;
  }
  return true;
}

bool SerialPort::open(const std::string& path, int baud, std::string* error) {
  close();
  if (!baudSupported(baud)) {
    setError(error, "unsupported baud rate " + std::to_string(baud));
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    setError(error, sysError("cannot open " + path));
    return false;
  }
  if (!isatty(fd)) {
    setError(error, path + " is not a terminal device");
    ::close(fd);
    return false;
  }
  if (ioctl(fd, TIOCEXCL) != 0) {
    setError(error, sysError("cannot lock " + path));
    ::close(fd);
    return false;
  }
  std::string cfg_error;
  if (!configureRaw(fd, baud, &cfg_error)) {
    setError(error, path + ": " + cfg_error);
    ::close(fd);
    return false;
  }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  path_ = path;
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) {
    ioctl(fd_, TIOCNXCL);  // the exclusive flag outlives us while another descriptor holds the tty
    ::close(fd_);
  }
  fd_ = -1;
}

ssize_t SerialPort::readAvailable(uint8_t* buf, size_t n, std::string* error) {
  if (fd_ < 0) {
    setError(error, "port not open");
    return -1;
  }
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) {
    if (errno == EINTR) return 0;
    setError(error, sysError("poll " + path_));
    return -1;
  }
  if (p.revents & POLLNVAL) {
    setError(error, path_ + ": descriptor no longer valid");
    return -1;
  }
  if (!(p.revents & (POLLIN | POLLHUP | POLLERR))) return 0;
  const ssize_t r = ::read(fd_, buf, n);
  if (r > 0) return r;
  if (r < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  if (r == 0 || (p.revents & POLLHUP)) {
    setError(error, path_ + ": hung up (device gone)");
  } else {
    setError(error, sysError("read " + path_));
  }
  return -1;
}

bool SerialPort::waitReadable(double timeout) const {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, msTimeout(timeout));
  return r > 0;
}

bool SerialPort::writeAll(const uint8_t* data, size_t n, double timeout, std::string* error) {
  if (fd_ < 0) {
    setError(error, "port not open");
    return false;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      setError(error, sysError("write " + path_));
      return false;
    }
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      setError(error, path_ + ": write timed out (" + std::to_string(done) + " of " + std::to_string(n) + " bytes)");
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, msTimeout(left)) < 0 && errno != EINTR) {
      setError(error, sysError("poll " + path_));
      return false;
    }
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
      setError(error, path_ + ": hung up (device gone)");
      return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------------------

void PseudoTerminal::open(const std::string& link) {
  close();
  const int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0) throw std::runtime_error(sysError("posix_openpt"));
  if (grantpt(m) != 0 || unlockpt(m) != 0) {
    const std::string e = sysError("grantpt/unlockpt");
    ::close(m);
    throw std::runtime_error(e);
  }
  char name[128];
  if (ptsname_r(m, name, sizeof name) != 0) {
    const std::string e = sysError("ptsname");
    ::close(m);
    throw std::runtime_error(e);
  }
  const int s = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0) {
    const std::string e = sysError(std::string("cannot open ") + name);
    ::close(m);
    throw std::runtime_error(e);
  }
  std::string err;
  // Raw on the slave side: no echo, no line editing, 8 bits through.
  if (!configureRaw(s, 115200, &err)) {
    ::close(s);
    ::close(m);
    throw std::runtime_error(std::string(name) + ": " + err);
  }
  if (!link.empty()) {
    struct stat st {};
    if (lstat(link.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
      ::close(s);
      ::close(m);
      throw std::runtime_error("refusing to replace " + link + ": it exists and is not a symlink");
    }
    const std::string tmp = link + ".tmp" + std::to_string(getpid());
    ::unlink(tmp.c_str());
    if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), link.c_str()) != 0) {
      const std::string e = sysError("cannot make the symlink " + link);
      ::unlink(tmp.c_str());
      ::close(s);
      ::close(m);
      throw std::runtime_error(e);
    }
  }
  master_ = m;
  slave_ = s;
  slave_path_ = name;
  link_ = link;
}

void PseudoTerminal::close() {
  if (master_ < 0) return;
  if (!link_.empty()) {
    // Remove the link only when it still points at our slave (another emulator may own it now).
    char target[256];
    const ssize_t n = ::readlink(link_.c_str(), target, sizeof target - 1);
    if (n > 0) {
      target[n] = 0;
      if (slave_path_ == target) ::unlink(link_.c_str());
    }
  }
  ::close(slave_);
  ::close(master_);
  master_ = slave_ = -1;
}

ssize_t PseudoTerminal::readAvailable(uint8_t* buf, size_t n, std::string* error) {
  if (master_ < 0) return 0;
  const ssize_t r = ::read(master_, buf, n);
  if (r >= 0) return r;
  if (errno == EAGAIN || errno == EINTR) return 0;
  // EIO: no slave open at all (cannot happen while we hold one) or the pty is being torn down.
  setError(error, sysError("read pty master"));
  return -1;
}

ssize_t PseudoTerminal::writeSome(const uint8_t* data, size_t n, std::string* error) {
  if (master_ < 0) return 0;
  const ssize_t w = ::write(master_, data, n);
  if (w >= 0) return w;
  if (errno == EAGAIN || errno == EINTR) return 0;
  setError(error, sysError("write pty master"));
  return -1;
}

}  // namespace base
}  // namespace yamabico_rl
