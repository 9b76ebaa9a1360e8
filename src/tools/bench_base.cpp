// yamabico_bench_base (./yamabico bench base): end-to-end latency of the yamabico_base driver on
// the emulator path, both directions:
//   command: a yamabico_rl/WheelCommand published on wheel_cmd -> its WHEEL_CMD frame read from the
//            wire (the pty master, playing the base)
//   sensor:  a SONAR frame written to the wire -> the yamabico_rl/SonarArray received on `sonar`
// The tool starts its own ROS master (unless --use-master), a pseudo-terminal, and the yamabico_base
// node (the installed binary beside this one) on it; it answers the handshake and streams ODOMETRY and
// STATUS like a base. Both clocks are this process's steady clock. A pty has no baud-rate delay: on a
// real line add the wire time, reported as wire_ms.
//
// Usage: yamabico_bench_base [--count 500] [--rate 20] [--baud 115200] [--use-master] [--verbose]
// Prints progress on stderr and one JSON object as the last line of stdout.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include <ros/ros.h>

#include "cli.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"
#include "yamabico_rl/base/serial_port.h"

using namespace yamabico_rl;
using namespace yamabico_rl::base;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::string selfDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  std::string p(buf);
  return p.substr(0, p.rfind('/'));
}

int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (s < 0 || bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    throw std::runtime_error("cannot find a free TCP port for the ROS master");
  }
  const int port = ntohs(a.sin_port);
  close(s);
  return port;
}

pid_t spawn(const std::vector<std::string>& args, bool verbose) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    if (!verbose) {
      FILE* devnull = std::fopen("/dev/null", "w");
      if (devnull) {
        dup2(fileno(devnull), 1);
        dup2(fileno(devnull), 2);
      }
    } else {
      dup2(2, 1);  // the child's output is progress: stderr
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

void stop(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGINT);
  for (int i = 0; i < 100; ++i) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

nlohmann::json summary(std::vector<double> v) {
  nlohmann::json j;
  j["samples"] = v.size();
  if (v.empty()) return j;
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))]; };
  double sum = 0;
  for (double x : v) sum += x;
  const auto r3 = [](double x) { return std::round(x * 1000.0) / 1000.0; };
  j["min_ms"] = r3(v.front());
  j["median_ms"] = r3(q(0.5));
  j["mean_ms"] = r3(sum / v.size());
  j["p90_ms"] = r3(q(0.9));
  j["p99_ms"] = r3(q(0.99));
  j["max_ms"] = r3(v.back());
  return j;
}

/** The base's side of the link, just enough for the driver: handshake, ODOMETRY, STATUS, SONAR on demand. */
class MiniBase {
 public:
  explicit MiniBase(const std::string& link) { pty_.open(link); }
  const std::string& slave() const { return pty_.slavePath(); }

  /** Reads and answers; every WHEEL_CMD decoded goes to `on_cmd` with its arrival time. */
  template <class F>
  void serve(double timeout_s, F on_cmd) {
    pollfd p{pty_.fd(), POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(std::ceil(timeout_s * 1000.0)));
    uint8_t buf[1024];
    std::string err;
    const ssize_t n = pty_.readAvailable(buf, sizeof buf, &err);
    const Clock::time_point now = Clock::now();
    if (n > 0) {
      frames_.clear();
      decoder_.feed(buf, static_cast<size_t>(n), frames_);
      for (const Frame& f : frames_) {
        if (f.type == static_cast<uint8_t>(MsgType::kHello)) {
          Version v;
          v.fw_major = 1; v.sonar_count = 12; v.watchdog_ms = 300; v.ticks_per_metre = 10000;
          v.max_wheel_speed_mm_s = 500; v.odom_rate_hz = 20; v.sonar_rate_hz = 10; v.status_rate_hz = 2;
          send(v);
          session_ = true;
        } else if (f.type == static_cast<uint8_t>(MsgType::kHeartbeat)) {
          Heartbeat h;
          if (parse(f, h) == ParseResult::kOk) {
            HeartbeatAck a;
            a.host_time_ms = h.host_time_ms;
            send(a);
          }
        } else if (f.type == static_cast<uint8_t>(MsgType::kWheelCmd)) {
          WheelCmd c;
          if (parse(f, c) == ParseResult::kOk) on_cmd(c, now);
        }
      }
    }
    if (session_ && now >= next_odom_) {
      Odometry o;
      send(o);
      next_odom_ = now + std::chrono::milliseconds(50);
    }
    if (session_ && now >= next_status_) {
      Status s;
      s.flags = Status::kHostSession;
      send(s);
      next_status_ = now + std::chrono::milliseconds(500);
    }
  }
  /** Writes a SONAR frame whose first range encodes @p tag; returns when it was written. */
  Clock::time_point sendSonar(uint16_t tag) {
    Sonar s;
    s.count = 12;
    for (int i = 0; i < 12; ++i) s.range_mm[i] = 1000;
    s.range_mm[0] = tag;
    send(s);
    return Clock::now();
  }
  bool session() const { return session_; }

 private:
  template <class M>
  void send(const M& m) {
    out_.clear();
    encode(m, seq_++, out_);
    std::string err;
    pty_.writeSome(out_.data(), out_.size(), &err);
  }
  PseudoTerminal pty_;
  FrameDecoder decoder_;
  std::vector<Frame> frames_;
  std::vector<uint8_t> out_;
  uint8_t seq_ = 0;
  bool session_ = false;
  Clock::time_point next_odom_, next_status_;
};

int run(int argc, char** argv) {
  cli::Args args(argc, argv, {"count", "rate", "baud"}, {"use-master", "verbose"});
  const int count = static_cast<int>(args.integer("count", 500));
  const double rate = args.number("rate", 20.0);
  const int baud = static_cast<int>(args.integer("baud", 115200));
  const bool verbose = args.has("verbose");
  if (count < 1 || count > 1000000) throw cli::UsageError("--count must be 1 .. 1000000");
  if (!(rate > 0.1 && rate <= 1000)) throw cli::UsageError("--rate must be in (0.1, 1000] Hz");
  if (!baudSupported(baud)) throw cli::UsageError("--baud " + std::to_string(baud) + " is not a supported rate");

  pid_t master = -1;
  if (!args.has("use-master")) {
    const int port = freePort();
    const std::string uri = "http://127.0.0.1:" + std::to_string(port);
    setenv("ROS_MASTER_URI", uri.c_str(), 1);
    master = spawn({"rosmaster", "--core", "-p", std::to_string(port)}, verbose);
    std::cerr << "bench base: private ROS master at " << uri << "\n";
  }
  int ros_argc = 1;
  char* ros_argv[] = {argv[0], nullptr};
  ros::init(ros_argc, ros_argv, "yamabico_bench_base", ros::init_options::AnonymousName | ros::init_options::NoRosout);
  for (int i = 0; i < 500 && !ros::master::check(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!ros::master::check()) {
    stop(master);
    throw std::runtime_error("no ROS master reachable at " + ros::master::getURI());
  }

  const std::string link = "/tmp/yamabico_bench_base_" + std::to_string(getpid());
  MiniBase base(link);
  const std::string node = selfDir() + "/yamabico_base";
  const std::string ns = "/yamabico_bench_base_" + std::to_string(getpid());
  const pid_t driver = spawn({node, "__name:=yamabico_base", "__ns:=" + ns, "_port:=" + link, "_baud:=" + std::to_string(baud)},
                             verbose);
  std::cerr << "bench base: driver " << node << " on " << base.slave() << " (" << link << ")\n";

  ros::NodeHandle nh(ns);
  ros::Publisher pub = nh.advertise<WheelCommand>("wheel_cmd", 10);
  std::mutex m;
  std::map<uint16_t, Clock::time_point> sonar_sent;
  std::vector<double> sensor_ms;
  int sonar_frames = 0;
  ros::Subscriber sub = nh.subscribe<SonarArray>(
      "sonar", 100,
      [&](const SonarArray::ConstPtr& msg) {
        const Clock::time_point now = Clock::now();
        if (msg->ranges.empty()) return;
        const auto tag = static_cast<uint16_t>(std::lround(msg->ranges[0] * 1000.0));
        std::lock_guard<std::mutex> lock(m);
        auto it = sonar_sent.find(tag);
        if (it == sonar_sent.end()) return;
        sensor_ms.push_back(ms(now - it->second));
        sonar_sent.erase(it);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  const auto cleanup = [&] {
    spinner.stop();
    stop(driver);
    stop(master);
  };
  // Wait for the handshake and both topic connections.
  const auto ignore = [](const WheelCmd&, Clock::time_point) {};
  const Clock::time_point deadline = Clock::now() + std::chrono::seconds(15);
  while (Clock::now() < deadline && !(base.session() && pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0)) {
    base.serve(0.01, ignore);
  }
  if (!base.session() || pub.getNumSubscribers() == 0) {
    cleanup();
    throw std::runtime_error("the driver did not connect within 15 s (run with --verbose to see its output)");
  }
  for (int i = 0; i < 20; ++i) base.serve(0.01, ignore);  // settle
  std::cerr << "bench base: connected; " << count << " commands at " << rate << " Hz\n";

  // Commands that differ from their predecessor, so each one's frame is told from the repeats.
  const int levels[8][2] = {{1, 1}, {-1, 1}, {1, -1}, {0, 1}, {-1, -1}, {1, 0}, {0, -1}, {-1, 0}};
  const int16_t speed = 200;  // the driver's default wheel_speed 0.2 m/s
  std::vector<double> command_ms;
  int lost = 0;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  Clock::time_point next = Clock::now();
  for (int k = 0; k < count && ros::ok(); ++k) {
    while (Clock::now() < next) base.serve(std::min(0.005, std::max(0.0, ms(next - Clock::now()) / 1000.0)), ignore);
    next += period;
    WheelCommand cmd;
    cmd.left = static_cast<int8_t>(levels[k % 8][0]);
    cmd.right = static_cast<int8_t>(levels[k % 8][1]);
    const WheelCmd want{static_cast<int16_t>(cmd.left * speed), static_cast<int16_t>(cmd.right * speed)};
    bool got = false;
    // Every other period also a sensor frame, written right away (tags 1..899 mm cycle).
    if (k % 2 == 0) {
      const auto tag = static_cast<uint16_t>(1 + (k / 2) % 899);
      std::lock_guard<std::mutex> lock(m);  // held while writing: the answer may come back at once
      sonar_sent[tag] = base.sendSonar(tag);
      ++sonar_frames;
    }
    cmd.header.stamp = ros::Time::now();
    const Clock::time_point t0 = Clock::now();
    pub.publish(cmd);
    const Clock::time_point give_up = t0 + std::chrono::milliseconds(500);
    while (!got && Clock::now() < give_up) {
      base.serve(0.002, [&](const WheelCmd& c, Clock::time_point at) {
        if (!got && c == want) {
          command_ms.push_back(ms(at - t0));
          got = true;
        }
      });
    }
    if (!got) ++lost;
    if ((k + 1) % 100 == 0) std::cerr << "bench base: " << (k + 1) << "/" << count << "\n";
  }
  for (int i = 0; i < 50; ++i) base.serve(0.002, ignore);  // the last sensor frames
  cleanup();

  nlohmann::json out;
  out["benchmark"] = "base";
  out["path"] = "emulator pty";
  out["baud"] = baud;
  out["commands"] = count;
  out["rate_hz"] = rate;
  out["command_to_wire"] = summary(command_ms);
  out["command_lost"] = lost;
  std::lock_guard<std::mutex> lock(m);
  out["sensor_to_topic"] = summary(sensor_ms);
  out["sensor_frames"] = sonar_frames;
  out["sensor_lost"] = sonar_frames - static_cast<int>(sensor_ms.size());
  // 10 bit times per byte (8N1): the serial line's own share on real hardware.
  out["wire_ms"] = {{"wheel_cmd_frame", std::round(11 * 10.0 / baud * 1e6) / 1000.0},
                    {"sonar_frame", std::round(36 * 10.0 / baud * 1e6) / 1000.0}};
  out["note"] = "pty: no baud-rate delay; add wire_ms on a real serial line";
  std::cout << out.dump() << std::endl;
  return lost > count / 10 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const cli::UsageError& e) {
    std::cerr << "yamabico_bench_base: " << e.what()
              << "\nusage: yamabico_bench_base [--count 500] [--rate 20] [--baud 115200] [--use-master] [--verbose]\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "yamabico_bench_base: " << e.what() << "\n";
    return 1;
  }
}
