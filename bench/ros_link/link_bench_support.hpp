#pragma once
// What the two ROS link benches share: a codec made through the loader, a percentile, and a
// free loopback port for a private rosmaster.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "loader.hpp"
#include "wisp/codec.hpp"

namespace wisp::bench {

inline PluginHandle<Codec> make_codec(PluginLoader& loader, const std::string& name,
                                      const std::string& yaml) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "bench"));
  const FoundPlugin& p = loader.find(name, PluginKind::kCodec);
  p.descriptor->schema().validate(*root, name);
  return loader.create<Codec>(p, Config(root, root.get(), name, 0));
}

/// The q-quantile (nearest rank) of v; 0 for none.
inline double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

}  // namespace wisp::bench
