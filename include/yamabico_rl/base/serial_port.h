#pragma once
/**
 * @file serial_port.h
 * @brief A serial port through termios: raw 8N1, no flow control, non-blocking, with timeouts
 * done by poll(). Also the pseudo-terminal the base emulator offers instead of a device.
 * Errors are returned as messages, never thrown at run time (a vanished device is an ordinary event).
 */
#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace yamabico_rl {
namespace base {

/** @brief True for the baud rates termios offers (9600 ... 921600). */
bool baudSupported(int baud);

/** @brief Sets @p fd to raw 8N1 at @p baud, no flow control; false with @p error on failure. */
bool configureRaw(int fd, int baud, std::string* error);

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /**
   * @brief Opens @p path (following symlinks) non-blocking and exclusive (TIOCEXCL), raw 8N1 at
   * @p baud, and discards whatever was waiting in its buffers. False with a message on failure.
   */
  bool open(const std::string& path, int baud, std::string* error);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

  /**
   * @brief Reads what is available without blocking. Returns the bytes read (0: nothing there),
   * or -1 when the port failed or hung up (device gone), with a message.
   */
  ssize_t readAvailable(uint8_t* buf, size_t n, std::string* error);
  /** @brief Waits up to @p timeout [s] for input; false on timeout. A hangup or error counts as input. */
  bool waitReadable(double timeout) const;
  /**
   * @brief Writes all @p n bytes, waiting up to @p timeout [s] in total for the port to take them.
   * False with a message on error or timeout (a partial write is then possible).
   */
  bool writeAll(const uint8_t* data, size_t n, double timeout, std::string* error);

 private:
  int fd_ = -1;
  std::string path_;
};

/**
 * @brief The master side of a pseudo-terminal whose slave behaves like a serial device (raw 8N1).
 * The master keeps a descriptor of its own slave open, so that a host closing and reopening the
 * device never hangs the master up. An optional symlink names the slave for the host.
 */
class PseudoTerminal {
 public:
  PseudoTerminal() = default;
  ~PseudoTerminal() { close(); }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  /**
   * @brief Opens a new pty; when @p link is not empty, makes it a symlink to the slave (replacing
   * an existing symlink, refusing any other kind of file). Throws std::runtime_error on failure.
   */
  void open(const std::string& link);
  /** @brief Closes both sides (the host sees a hangup) and removes the symlink. */
  void close();
  bool isOpen() const { return master_ >= 0; }
  int fd() const { return master_; }
  /** @brief The slave device (/dev/pts/N). */
  const std::string& slavePath() const { return slave_path_; }
  const std::string& link() const { return link_; }

  /** @brief Reads what is available (0: nothing); -1 on error with a message. */
  ssize_t readAvailable(uint8_t* buf, size_t n, std::string* error);
  /** @brief Writes what the pty takes now; returns the bytes written (less when its buffer is full). */
  ssize_t writeSome(const uint8_t* data, size_t n, std::string* error);

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
  std::string link_;
};

}  // namespace base
}  // namespace yamabico_rl
