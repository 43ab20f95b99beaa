#include <algorithm>
#include <chrono>
#include <limits>
#include <set>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/delay_relay.hpp>

namespace sarpd::ros1 {

namespace {

teleop::TimeNs steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void DelayRelayOptions::validate() const {
  link.validate();
  if (link.duplicate_probability != 0.0)
    throw Error::inOptions("DelayRelayOptions", "link.duplicate_probability",
                           "the relay does not duplicate messages: must be 0");
  if (routes.empty()) throw Error::inOptions("DelayRelayOptions", "routes", "no topic to relay");
  if (queue_size < 1)
    throw Error::inOptions("DelayRelayOptions", "queue_size",
                           fmt::format("must be at least 1, got {}", queue_size));
  std::set<std::string> ins;
  std::set<std::string> outs;
  for (const RelayRoute& r : routes) {
    if (r.in.empty() || r.out.empty())
      throw Error::inOptions("DelayRelayOptions", "routes", "a route has an empty topic name");
    if (r.in == r.out)
      throw Error::inOptions("DelayRelayOptions", "routes",
                             fmt::format("'{}' would be relayed onto itself", r.in));
    if (!ins.insert(r.in).second || !outs.insert(r.out).second)
      throw Error::inOptions("DelayRelayOptions", "routes",
                             fmt::format("'{}' -> '{}': a topic is relayed twice", r.in, r.out));
  }
  for (const std::string& out : outs)
    if (ins.count(out))
      throw Error::inOptions("DelayRelayOptions", "routes",
                             fmt::format("'{}' is both an input and an output", out));
}

DelayRelay::DelayRelay(::ros::NodeHandle& nh, DelayRelayOptions options)
    : nh_(nh), options_(std::move(options)) {
  options_.validate();
  for (const RelayRoute& r : options_.routes)
    routes_.push_back(std::make_unique<Route>(r, options_.link));
  for (auto& route : routes_) {
    Route* raw = route.get();
    const boost::function<void(const ::ros::MessageEvent<const topic_tools::ShapeShifter>&)>
        callback = [this, raw](const ::ros::MessageEvent<const topic_tools::ShapeShifter>& e) {
          // A latched input (dVRK's operating_state, published on change) stays latched: a
          // console that starts later still hears the arm's state.
          const auto& header = e.getConnectionHeader();
          const auto latching = header.find("latching");
          if (latching != header.end() && latching->second == "1") raw->latched = true;
          received(*raw, e.getMessage());
        };
    ::ros::SubscribeOptions so;
    so.initByFullCallbackType<const ::ros::MessageEvent<const topic_tools::ShapeShifter>&>(
        raw->topics.in, static_cast<std::uint32_t>(options_.queue_size), callback);
    so.transport_hints = ::ros::TransportHints().tcpNoDelay();
    route->subscriber = nh_.subscribe(so);
  }
  worker_ = std::thread([this] { run(); });
}

DelayRelay::~DelayRelay() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void DelayRelay::received(Route& route, const Message& msg) {
  // The arrival time, not the message's stamp: the relay delays what it is given, whatever the
  // sender's clock says (the stamp travels untouched in the bytes).
  const teleop::TimeNs now = steadyNowNs();
  (void)route.channel.send(msg, now, now);
  // Taking the lock orders this send before or after the worker's look at the channels: it
  // either sees the message or is already waiting, and this wakes it.
  { const std::lock_guard lock(mutex_); }
  wake_.notify_all();
}

void DelayRelay::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    teleop::TimeNs next = std::numeric_limits<teleop::TimeNs>::max();
    for (const auto& route : routes_)
      next = std::min(next, route->channel.nextDeliveryTime().value_or(next));
    const teleop::TimeNs now = steadyNowNs();
    if (next > now) {
      // Woken early by a new message (which may be due sooner) or at the next delivery; at most
      // 100 ms without looking.
      const teleop::TimeNs wait = std::min<teleop::TimeNs>(next - now, 100'000'000);
      wake_.wait_for(lock, std::chrono::nanoseconds(wait));
      continue;
    }
    for (auto& route : routes_) {
      for (auto& envelope : route->channel.receive(steadyNowNs())) {
        if (!route->publisher)
          route->publisher = envelope.payload->advertise(
              nh_, route->topics.out, static_cast<std::uint32_t>(options_.queue_size),
              route->latched.load());
        route->publisher.publish(envelope.payload);
        ++route->published;
        const double late = teleop::nsToSeconds(steadyNowNs() - envelope.deliver_at);
        route->total_late_s += late;
        route->max_late_s = std::max(route->max_late_s, late);
      }
    }
  }
}

std::vector<RelayRouteStats> DelayRelay::stats() const {
  std::vector<RelayRouteStats> out;
  const std::lock_guard lock(mutex_);
  for (const auto& route : routes_)
    out.push_back(
        {route->topics.in, route->topics.out, route->channel.stats(), route->published,
         route->published ? route->total_late_s / static_cast<double>(route->published) : 0.0,
         route->max_late_s});
  return out;
}

}  // namespace sarpd::ros1
