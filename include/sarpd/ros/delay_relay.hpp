#pragma once

// sarpd_delay's relay (docs/architecture.md, eq. 3): every message on each input topic is
// republished on its output topic `delay` later, plus optional jitter and loss, whatever its type,
// byte for byte (so header stamps are kept). The schedule is teleop::DelayChannel's, per topic: the
// same seed gives the same losses and jitter as in the simulator's link.
//
// Messages are held as topic_tools::ShapeShifter (the serialised bytes and the type); an output
// is advertised with its input's type when the first message comes. One worker thread publishes
// each message when it is due, on the steady clock; subscriber callbacks only queue.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <ros/ros.h>
#include <string>
#include <thread>
#include <topic_tools/shape_shifter.h>
#include <vector>

#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::ros1 {

struct RelayRoute {
  std::string in;   ///< topic subscribed
  std::string out;  ///< topic published, delayed
};

struct DelayRelayOptions {
  teleop::DelayChannelOptions link;  ///< delay_s is one way
  std::vector<RelayRoute> routes;
  int queue_size = 100;  ///< per topic, each way (100 images at 30 Hz: 3 s behind before a drop)
  /// Throws sarpd::Error::inOptions("DelayRelayOptions", field, ...): at least one route, no
  /// empty or repeated topic, an output that is not also an input.
  void validate() const;
};

struct RelayRouteStats {
  std::string in;
  std::string out;
  teleop::DelayChannelStats link;
  std::uint64_t published = 0;
  /// How much later than due (arrival + delay + jitter) each message was published, on the
  /// steady clock: the relay's own error, before the network's.
  double mean_late_s = 0.0;
  double max_late_s = 0.0;
};

class DelayRelay {
 public:
  DelayRelay(::ros::NodeHandle& nh, DelayRelayOptions options);
  ~DelayRelay();
  DelayRelay(const DelayRelay&) = delete;
  DelayRelay& operator=(const DelayRelay&) = delete;

  [[nodiscard]] std::vector<RelayRouteStats> stats() const;

 private:
  using Message = boost::shared_ptr<const topic_tools::ShapeShifter>;
  struct Route {
    RelayRoute topics;
    teleop::DelayChannel<Message> channel;
    ::ros::Subscriber subscriber;
    ::ros::Publisher publisher;        ///< advertised on the first message
    std::atomic<bool> latched{false};  ///< its input is latched: so is the output
    std::uint64_t published = 0;
    double total_late_s = 0.0;
    double max_late_s = 0.0;
    explicit Route(RelayRoute r, const teleop::DelayChannelOptions& link)
        : topics(std::move(r)), channel(link) {}
  };

  void received(Route& route, const Message& msg);
  void run();

  ::ros::NodeHandle nh_;
  DelayRelayOptions options_;
  std::vector<std::unique_ptr<Route>> routes_;
  mutable std::mutex mutex_;  // guards publishers, counters and the wake-up
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace sarpd::ros1
