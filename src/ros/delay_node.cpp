// sarpd_delay: the delayed link as a ROS node (docs/ros.md). Every topic in ~topics is
// subscribed under ~in_ns and republished under ~out_ns ~delay_s later, whatever its type, stamps
// untouched; ~jitter_s and ~loss_probability (with ~seed) as in the simulator's link. Run one per
// direction: feedback (robot -> console) and commands (console -> robot).

#include <csignal>
#include <ros/ros.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/delay_relay.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>

namespace {

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  using namespace sarpd::ros1;
  DelayRelayOptions options;
  options.link.delay_s = param<double>(pnh, "delay_s", 0.5);
  options.link.jitter_s = param<double>(pnh, "jitter_s", 0.0);
  options.link.loss_probability = param<double>(pnh, "loss_probability", 0.0);
  options.link.seed = unsignedParam(pnh, "seed", 1);
  options.queue_size = param<int>(pnh, "queue_size", options.queue_size);
  const std::string in_ns = param<std::string>(pnh, "in_ns", "");
  const std::string out_ns = param<std::string>(pnh, "out_ns", "");
  for (const std::string& topic : stringList(pnh, "topics", {}))
    options.routes.push_back({joinTopic(in_ns, topic), joinTopic(out_ns, topic)});
  DelayRelay relay(nh, options);
  ROS_INFO("sarpd_delay: %zu topics from '%s' to '%s', %.3f s one way (jitter %.3f s, loss %.3f)",
           options.routes.size(), in_ns.c_str(), out_ns.c_str(), options.link.delay_s,
           options.link.jitter_s, options.link.loss_probability);
  // Callbacks only queue; two threads keep a big image from holding up a small message.
  ::ros::AsyncSpinner spinner(2);
  spinner.start();
  ::ros::waitForShutdown();
  for (const RelayRouteStats& s : relay.stats())
    sayAfterShutdown(
        fmt::format("sarpd_delay: {} -> {}: {} received, {} lost, {} published, "
                    "{:.2f} ms late on average, {:.2f} ms at most",
                    s.in, s.out, s.link.sent, s.link.lost, s.published, 1e3 * s.mean_late_s,
                    1e3 * s.max_late_s));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_delay", run);
}
