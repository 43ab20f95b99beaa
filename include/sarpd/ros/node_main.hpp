#pragma once

// What every sarpd node's main() does: ros::init, the node's body, and the project's error rule
// (docs/architecture.md): a configuration error (sarpd::Error) is one line on stderr ("[FATAL]
// node: what") and exit code 2.

#include <cstdio>
#include <functional>
#include <ros/ros.h>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/problem_log.hpp>

namespace sarpd::ros1 {

inline int runNode(int argc, char** argv, const char* name, const std::function<int()>& body) {
  ::ros::init(argc, argv, name);
  try {
    return body();
  } catch (const Error& e) {
    // Straight to stderr: rosconsole may not flush before the process ends.
    std::fputs(fmt::format("[FATAL] {}: {}\n", name, e.what()).c_str(), stderr);
    std::fflush(stderr);
    return 2;
  }
}

/// A line for the node's output once ROS has shut down (rosconsole no longer prints then): the
/// node's summary of its run.
inline void sayAfterShutdown(const std::string& line) {
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

/// A per-message problem (docs/architecture.md): logged the first time this kind comes on this
/// topic, counted always; the caller drops the message.
inline void warnOnce(ProblemLog& log, const char* node, const std::string& topic,
                     const std::string& problem) {
  if (log.first(topic + ": " + problem))
    ROS_WARN("%s: %s: %s: dropped (said once; more like it are counted)", node, topic.c_str(),
             problem.c_str());
}

}  // namespace sarpd::ros1
