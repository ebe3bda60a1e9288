#include "master_watchdog.hpp"

#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <chrono>
#include <map>
#include <set>
#include <string>

namespace wisp::ros1 {
namespace {

using XmlRpc::XmlRpcValue;

bool is_list(const XmlRpcValue& v) {
  return v.valid() && v.getType() == XmlRpcValue::TypeArray;
}

// Calls a method of this node's own slave API (getPublications, getBusInfo, publisherUpdate);
// the value of a successful [code, status, value] answer.
bool call_self(const char* method, const XmlRpcValue& params, XmlRpcValue& value) {
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(ros::XMLRPCManager::instance()->getServerURI(), host, port))
    return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpcValue answer;
  if (!client.execute(method, params, answer) || client.isFault()) return false;
  if (!is_list(answer) || answer.size() < 3 || answer[0].getType() != XmlRpcValue::TypeInt ||
      static_cast<int>(answer[0]) != 1)
    return false;
  value = answer[2];
  return true;
}

// The [[topic, type], ...] answer of getPublications / getSubscriptions.
std::map<std::string, std::string> topics_of(const char* method, const std::string& me) {
  std::map<std::string, std::string> out;
  XmlRpcValue params, list;
  params[0] = me;
  if (!call_self(method, params, list) || !is_list(list)) return out;
  for (int i = 0; i < list.size(); ++i)
    if (is_list(list[i]) && list[i].size() >= 2 &&
        list[i][0].getType() == XmlRpcValue::TypeString &&
        list[i][1].getType() == XmlRpcValue::TypeString)
      out[static_cast<std::string>(list[i][0])] = static_cast<std::string>(list[i][1]);
  return out;
}

// Per subscribed topic, the publishers (their slave URIs) this node is connected to now.
std::map<std::string, std::set<std::string>> connected_publishers(const std::string& me) {
  std::map<std::string, std::set<std::string>> out;
  XmlRpcValue params, bus;
  params[0] = me;
  if (!call_self("getBusInfo", params, bus) || !is_list(bus)) return out;
  for (int i = 0; i < bus.size(); ++i) {
    XmlRpcValue& c = bus[i];  // [id, destination, direction, transport, topic, connected, ...]
    if (!is_list(c) || c.size() < 5 || c[1].getType() != XmlRpcValue::TypeString ||
        c[2].getType() != XmlRpcValue::TypeString || c[4].getType() != XmlRpcValue::TypeString)
      continue;
    if (static_cast<std::string>(c[2]) == "i")
      out[static_cast<std::string>(c[4])].insert(static_cast<std::string>(c[1]));
  }
  return out;
}

}  // namespace

MasterWatchdog::MasterWatchdog(double period_s)
    : period_s_(period_s), thread_([this] { watch(); }) {}

MasterWatchdog::~MasterWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void MasterWatchdog::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::duration<double>(period_s_),
                         [this] { return stopping_; })) {
    if (!ros::isStarted() || ros::isShuttingDown()) continue;
    lock.unlock();
    check_once();
    lock.lock();
  }
}

void MasterWatchdog::check_once() {
  const std::string me = ros::this_node::getName();
  XmlRpcValue request, response, payload;
  request[0] = me;
  request[1] = me;
  if (ros::master::execute("lookupNode", request, response, payload, false)) return;  // known
  // No answer: the master is down, nothing to do until it is back. An answer other than
  // success (code 1): it does not know this node, so it restarted.
  if (!is_list(response) || response.size() < 1 ||
      response[0].getType() != XmlRpcValue::TypeInt || static_cast<int>(response[0]) == 1)
    return;

  const std::string my_uri = ros::XMLRPCManager::instance()->getServerURI();
  size_t publications = 0, subscriptions = 0;
  for (const auto& [topic, type] : topics_of("getPublications", me)) {
    XmlRpcValue r, res, pay;
    r[0] = me, r[1] = topic, r[2] = type, r[3] = my_uri;
    publications += ros::master::execute("registerPublisher", r, res, pay, false);
  }
  const auto connected = connected_publishers(me);
  for (const auto& [topic, type] : topics_of("getSubscriptions", me)) {
    XmlRpcValue r, res, publishers;
    r[0] = me, r[1] = topic, r[2] = type, r[3] = my_uri;
    if (!ros::master::execute("registerSubscriber", r, res, publishers, false)) continue;
    ++subscriptions;
    // Publishers that registered with the new master before us: connect to them. A
    // publisherUpdate names every publisher of the topic (the ones missing are dropped), so
    // it also names those this node is connected to already.
    std::set<std::string> uris;
    if (connected.count(topic)) uris = connected.at(topic);
    if (is_list(publishers))
      for (int i = 0; i < publishers.size(); ++i)
        if (publishers[i].getType() == XmlRpcValue::TypeString)
          uris.insert(static_cast<std::string>(publishers[i]));
    if (uris.empty()) continue;
    XmlRpcValue update, ignored;
    update[0] = std::string("/master");
    update[1] = topic;
    int k = 0;
    for (const auto& u : uris) update[2][k++] = u;
    call_self("publisherUpdate", update, ignored);
  }
  ++reregistrations_;
  ROS_WARN("wisp: the ROS master at %s did not know node %s (it restarted?): registered %zu "
           "publications and %zu subscriptions again",
           ros::master::getURI().c_str(), me.c_str(), publications, subscriptions);
}

}  // namespace wisp::ros1
