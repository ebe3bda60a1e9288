#pragma once
// A private ROS master for a test: rosmaster on loopback, on a free port, with its own
// ROS_HOME, started and stopped by the test (by its pid, never by name). Child processes
// (`wisp run`, `wisp stream`) inherit ROS_MASTER_URI, ROS_IP and ROS_HOME from setenv().
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "wisp_cli.hpp"

namespace wisp::test {

/// A TCP port on 127.0.0.1 that was free a moment ago (bind to 0, read it back, close).
inline int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (fd >= 0) ::close(fd);
    return 0;
  }
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// Starts `sh -c command` in the background; its pid.
inline pid_t spawn(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group, so stop() reaches its children too
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Waits up to `timeout_s` for `pid`; its exit code, or -1 (then it is killed).
inline int wait_for(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

class RosMaster {
 public:
  /// Starts rosmaster; ok() is false (with why()) when it is not installed or did not come up.
  explicit RosMaster(const TempDir& dir) {
    if (std::system("command -v rosmaster >/dev/null 2>&1") != 0) {
      why_ = "rosmaster is not installed (./setup.sh --with-ros installs ros-core)";
      return;
    }
    port_ = free_loopback_port();
    uri_ = "http://127.0.0.1:" + std::to_string(port_);
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    ::setenv("ROS_HOME", dir.file("ros_home").c_str(), 1);
    ::setenv("ROS_LOG_DIR", dir.file("ros_home/log").c_str(), 1);
    pid_ = spawn("exec rosmaster --core -p " + std::to_string(port_) + " > " +
                 shell_quote(dir.file("rosmaster.log")) + " 2>&1");
    // Up when it answers on its port.
    for (int i = 0; i < 200; ++i) {
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      a.sin_port = htons(static_cast<uint16_t>(port_));
      const bool up = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
      ::close(fd);
      if (up) {
        ok_ = true;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    why_ = "rosmaster did not answer on port " + std::to_string(port_) + " within 10 s: " +
           read_file(dir.file("rosmaster.log"));
  }
  ~RosMaster() { stop(); }
  void stop() {
    if (pid_ > 0) {
      ::kill(-pid_, SIGTERM);
      wait_for(pid_, 10);
      pid_ = -1;
    }
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  const std::string& uri() const { return uri_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  bool ok_ = false;
  std::string uri_, why_;
};

/// The master of this test process: started on first use, stopped when the process ends.
/// One for all the tests of a process, because roscpp binds a process's node to the master
/// URI it was initialised with (ctest runs each test in a process of its own anyway).
inline RosMaster& process_master() {
  static TempDir dir;
  static RosMaster master(dir);
  return master;
}

}  // namespace wisp::test
