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
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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
  explicit RosMaster(const TempDir& dir) : log_(dir.file("rosmaster.log")) {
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
    launch();
  }
  ~RosMaster() { stop(); }
  void stop() {
    if (pid_ > 0) {
      ::kill(-pid_, SIGTERM);
      wait_for(pid_, 10);
      pid_ = -1;
    }
  }
  /// Stops the master and starts a new one on the same port: it knows no node (a master that
  /// restarted); false when the new one did not come up.
  bool restart() {
    stop();
    launch();
    return ok_;
  }
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  const std::string& uri() const { return uri_; }

 private:
  void launch() {
    ok_ = false;
    pid_ = spawn("exec rosmaster --core -p " + std::to_string(port_) + " >> " +
                 shell_quote(log_) + " 2>&1");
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
           read_file(log_);
  }

  std::string log_;
  pid_t pid_ = -1;
  int port_ = 0;
  bool ok_ = false;
  std::string uri_, why_;
};

/// Output of `sh -c command` (stdout), and its exit status in `status`.
inline std::string shell_output(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = ::pclose(p);
  if (status) *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

/// The TCP ports process `pid` listens on (its XML-RPC and TCPROS servers, for a ROS node).
inline std::vector<int> listening_ports(pid_t pid) {
  std::vector<int> ports;
  const std::string table = shell_output("ss -ltnpH 2>/dev/null");
  const std::string tag = "pid=" + std::to_string(pid) + ",";
  size_t start = 0;
  while (start < table.size()) {
    const size_t end = std::min(table.find('\n', start), table.size());
    const std::string line = table.substr(start, end - start);
    start = end + 1;
    if (line.find(tag) == std::string::npos) continue;
    // Columns: State Recv-Q Send-Q Local:Port Peer:Port Process
    std::istringstream cols(line);
    std::string state, rq, sq, local;
    cols >> state >> rq >> sq >> local;
    const size_t colon = local.rfind(':');
    if (colon != std::string::npos) ports.push_back(std::atoi(local.c_str() + colon + 1));
  }
  return ports;
}

/// Destroys every established loopback TCP connection to `ports` (`ss -K`, which needs root
/// and a kernel with INET_DIAG_DESTROY): both ends see the connection drop, as when a robot's
/// link goes down. The number of sockets destroyed; 0 when none could be.
inline int drop_connections_to(const std::vector<int>& ports) {
  if (ports.empty()) return 0;
  std::string filter;
  for (int p : ports) filter += (filter.empty() ? "" : " or ") + std::string("dport = :") + std::to_string(p);
  // ss prints each socket it destroyed (without a state column: the state is given).
  const std::string out =
      shell_output("ss -K -tnH state established dst 127.0.0.1 '( " + filter + " )' 2>/dev/null");
  int killed = 0;
  for (char c : out) killed += c == '\n';
  return killed;
}

/// The master of this test process: started on first use, stopped when the process ends.
/// One for all the tests of a process, because roscpp binds a process's node to the master
/// URI it was initialised with (ctest runs each test in a process of its own anyway).
inline RosMaster& process_master() {
  static TempDir dir;
  static RosMaster master(dir);
  return master;
}

}  // namespace wisp::test
