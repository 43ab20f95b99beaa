#pragma once

// The communication delay between console and robot (paper eq. 3): every master command reaches
// the robot d/2 later, every robot message (joints, images) reaches the console d/2 later. One
// DelayChannel is one direction. It delivers each message `delay_s` after it was sent, plus an
// optional bounded jitter, and may lose, duplicate or reorder messages; the sender's own stamp
// travels with the payload untouched. Time windows (DelayChannelOptions::windows) change the
// jitter, loss and reordering for the messages sent in them, or take the link down altogether, so
// that a fault schedule can script a storm or an outage.
//
// Exactness: all times are integer nanoseconds and the delay is converted once, at construction,
// so with delay 0.5 s and a clock stepping 1 ms a message sent at step n is due exactly at step
// n + 500, for any number of steps.
//
// Determinism: the fate of message n (lost or not, its jitter, whether it is duplicated and the
// duplicate's jitter) is a function of (seed, n) and of the conditions it was sent under only:
// four fixed draws from a counter-based SplitMix64 stream, independent of the options, of the
// clock and of thread timing. A window changes what the draws are compared with, never the draws.
// Hence the same seed gives the same schedule on every platform, and two channels with the same
// seed but, say, different loss probabilities give the surviving messages the same jitter.
//
// Threads: every member function takes one internal std::mutex, so a sender thread and a receiver
// thread (or several of each) may call send() and receive() at the same time. Nothing blocks for
// longer than one heap operation per message.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::teleop {

/// A stretch of channel time in which messages SENT at `now` in [start_s, end_s) see different
/// link conditions than the base options. The window is about when a message leaves, not when it
/// would arrive: a message sent just before an outage is still delivered during it.
struct LinkWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  bool outage = false;            ///< every message sent in the window is lost (the link is down)
  double jitter_s = 0.0;          ///< replaces DelayChannelOptions::jitter_s in the window
  double loss_probability = 0.0;  ///< replaces loss_probability in the window
  bool allow_reordering = false;  ///< replaces allow_reordering in the window
};

struct DelayChannelOptions {
  /// Longest accepted delay_s and jitter_s (about 11.6 days): anything longer is a unit mistake.
  static constexpr double kMaxSeconds = 1e6;

  double delay_s = 0.5;           ///< one-way delay: the paper's d/2 for its 1 s round trip
  double jitter_s = 0.0;          ///< each message waits an extra delay uniform in [0, jitter_s]
  double loss_probability = 0.0;  ///< each message is lost with this probability
  /// false: delivery in send order even with jitter. A message is never delivered before the
  /// one sent before it: its delivery time is max(its own, the previous delivery's).
  bool allow_reordering = false;
  /// A message that is not lost is delivered a second time with this probability, at or after
  /// the first delivery, with its own jitter; the copy is flagged Envelope::duplicate.
  double duplicate_probability = 0.0;
  std::uint64_t seed = 1;  ///< same seed, same schedule
  /// Stretches of channel time with other conditions (outage, jitter, loss, reordering), sorted
  /// by start and not overlapping. Outside them the fields above apply; empty: they apply always.
  std::vector<LinkWindow> windows = {};

  /// Throws sarpd::Error "DelayChannelOptions.<field>: ..." for the first bad field: delay_s and
  /// jitter_s must be finite and in [0, kMaxSeconds], the probabilities in [0, 1]; each window
  /// must have 0 <= start_s < end_s <= kMaxSeconds, a valid jitter_s and loss_probability, and
  /// start at or after the previous window's end ("windows[i].start_s: ...").
  void validate() const;
};

enum class SendStatus {
  kQueued,                    ///< scheduled for delivery
  kLost,                      ///< dropped by the simulated network; it used a sequence number
  kLostOutage,                ///< sent while a LinkWindow had the link down; used a number too
  kRejectedStampNotMonotonic  ///< sender stamp before the previous send's: not sent, no number used
};

[[nodiscard]] constexpr std::string_view toString(SendStatus s) {
  switch (s) {
    case SendStatus::kQueued:
      return "queued";
    case SendStatus::kLost:
      return "lost";
    case SendStatus::kLostOutage:
      return "lost: link outage";
    case SendStatus::kRejectedStampNotMonotonic:
      return "rejected: sender stamp not monotonic";
  }
  return "unknown";
}

template <typename T>
struct Envelope {
  T payload;
  TimeNs sender_stamp = 0;     ///< the stamp given to send(), e.g. when the joints were measured
  std::uint64_t sequence = 0;  ///< per channel, from 0, one per accepted send (lost ones included)
  TimeNs sent_at = 0;          ///< channel time of send()
  TimeNs deliver_at = 0;       ///< sent_at + delay + jitter (later, in order, without reordering)
  bool duplicate = false;      ///< true for the second delivery of a duplicated message
};

/// Plain counters, read with DelayChannel::stats(). After the channel is drained:
/// sent == lost + delivered - duplicated.
struct DelayChannelStats {
  std::uint64_t sent = 0;         ///< accepted sends (queued or lost), = sequence numbers used
  std::uint64_t lost = 0;         ///< of those, lost (to the loss draw or to an outage)
  std::uint64_t outage_lost = 0;  ///< of the lost, those sent during an outage window
  std::uint64_t duplicated = 0;   ///< duplicates scheduled
  std::uint64_t delivered = 0;    ///< envelopes handed out by receive(), duplicates included
  std::uint64_t rejected = 0;     ///< sends refused for a stamp going backwards
};

namespace detail {

/// Word `index` of the SplitMix64 stream seeded with `state` (Steele, Lea & Flood 2014), computed
/// directly, so that message n's draws do not depend on how many draws came before.
[[nodiscard]] constexpr std::uint64_t splitMix64At(std::uint64_t state, std::uint64_t index) {
  std::uint64_t z = state + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Uniform in [0, 1) from the top 53 bits.
[[nodiscard]] constexpr double unitInterval(std::uint64_t word) {
  return static_cast<double>(word >> 11) * (1.0 / 9007199254740992.0);
}

/// a + b for b >= 0, saturating at the largest TimeNs instead of overflowing.
[[nodiscard]] constexpr TimeNs saturatingAdd(TimeNs a, TimeNs b) {
  return a > std::numeric_limits<TimeNs>::max() - b ? std::numeric_limits<TimeNs>::max() : a + b;
}

}  // namespace detail

/// One direction of the delayed link, carrying values of type T (copyable if
/// duplicate_probability > 0). Not copyable or movable (it owns a mutex); hold it by value in
/// the component that owns the link and hand out references.
template <typename T>
class DelayChannel {
 public:
  /// Validates the options (sarpd::Error naming the field) and converts the delay, the jitter
  /// and the windows to nanoseconds once.
  explicit DelayChannel(DelayChannelOptions options = {});

  DelayChannel(const DelayChannel&) = delete;
  DelayChannel& operator=(const DelayChannel&) = delete;

  /// Sends `payload` at channel time `now`. Assigns the next sequence number and schedules
  /// delivery at now + delay + jitter, under the conditions of the window `now` falls in (or the
  /// base options); a per-message problem is a status, never an exception.
  /// `sender_stamp` must not be before the previous accepted send's stamp (equal is fine).
  /// When `now` does not go backwards between sends (one sender reading a monotonic clock),
  /// delay <= deliver_at - sent_at <= delay + jitter, with the jitter of the conditions the
  /// message was sent under. One exception: a message sent without reordering never overtakes an
  /// earlier one, so one sent shortly after a window of larger jitter may wait behind that
  /// window's messages, up to window end + delay + window jitter.
  SendStatus send(T payload, TimeNs sender_stamp, TimeNs now);
  SendStatus send(T payload, TimeNs sender_stamp, const Clock& clock) {
    return send(std::move(payload), sender_stamp, clock.now());
  }

  /// Every message due at or before `now`, removed from the channel, in delivery order:
  /// by deliver_at, ties by sequence, an original before its duplicate.
  [[nodiscard]] std::vector<Envelope<T>> receive(TimeNs now);
  [[nodiscard]] std::vector<Envelope<T>> receive(const Clock& clock) {
    return receive(clock.now());
  }

  /// When the next message is due, or nothing when none is in flight.
  [[nodiscard]] std::optional<TimeNs> nextDeliveryTime() const;
  /// Envelopes scheduled and not yet received (duplicates count).
  [[nodiscard]] std::size_t inFlight() const;
  [[nodiscard]] DelayChannelStats stats() const;

  [[nodiscard]] const DelayChannelOptions& options() const { return options_; }
  [[nodiscard]] TimeNs delayNs() const { return delay_ns_; }
  [[nodiscard]] TimeNs jitterNs() const { return base_.jitter_ns; }

 private:
  // Draw slots of message n: 4n + k.
  enum Draw : std::uint64_t {
    kLossDraw = 0,
    kJitterDraw = 1,
    kDuplicateDraw = 2,
    kDupJitterDraw = 3
  };

  /// Heap order: the earliest (deliver_at, sequence, duplicate) on top.
  struct Later {
    bool operator()(const Envelope<T>& a, const Envelope<T>& b) const {
      return std::tie(a.deliver_at, a.sequence, a.duplicate) >
             std::tie(b.deliver_at, b.sequence, b.duplicate);
    }
  };

  /// The link conditions a message is sent under: the base options' or a window's, in ns.
  struct Conditions {
    TimeNs start_ns = 0;  ///< the window [start_ns, end_ns); unused for the base
    TimeNs end_ns = 0;
    bool outage = false;
    TimeNs jitter_ns = 0;
    double loss_probability = 0.0;
    bool allow_reordering = false;
  };

  /// The window holding `now`, else the base. Windows are sorted and disjoint, so the only
  /// candidate is the last one starting at or before `now`.
  [[nodiscard]] const Conditions& conditionsAt(TimeNs now) const {
    if (windows_.empty()) return base_;
    const auto after =
        std::upper_bound(windows_.begin(), windows_.end(), now,
                         [](TimeNs t, const Conditions& w) { return t < w.start_ns; });
    if (after == windows_.begin()) return base_;
    const Conditions& candidate = *std::prev(after);
    return now < candidate.end_ns ? candidate : base_;
  }

  [[nodiscard]] std::uint64_t draw(std::uint64_t sequence, Draw k) const {
    return detail::splitMix64At(seed_state_, 4 * sequence + k);
  }
  [[nodiscard]] TimeNs jitter(std::uint64_t sequence, Draw k, TimeNs jitter_ns) const {
    if (jitter_ns == 0) return 0;
    // Modulo bias is below (jitter_ns + 1) / 2^64 (< 1e-4 even at kMaxSeconds): negligible.
    return static_cast<TimeNs>(draw(sequence, k) % (static_cast<std::uint64_t>(jitter_ns) + 1));
  }
  /// Applies the in-order rule unless `reordering`, and records the latest scheduled delivery
  /// either way: a message sent in order after a reordering window must not overtake the
  /// window's messages. Call with the mutex held.
  TimeNs ordered(TimeNs deliver_at, bool reordering) {
    if (!reordering) deliver_at = std::max(deliver_at, last_scheduled_);
    last_scheduled_ = std::max(last_scheduled_, deliver_at);
    return deliver_at;
  }
  void schedule(Envelope<T>&& envelope) {
    in_flight_.push_back(std::move(envelope));
    std::push_heap(in_flight_.begin(), in_flight_.end(), Later{});
  }

  DelayChannelOptions options_;
  TimeNs delay_ns_ = 0;
  Conditions base_;                  // the base options' conditions
  std::vector<Conditions> windows_;  // options_.windows in ns, sorted by start, disjoint
  std::uint64_t seed_state_ = 0;

  mutable std::mutex mutex_;            // guards everything below
  std::vector<Envelope<T>> in_flight_;  // a min-heap under Later
  std::uint64_t next_sequence_ = 0;
  std::optional<TimeNs> last_stamp_;
  TimeNs last_scheduled_ = std::numeric_limits<TimeNs>::min();
  DelayChannelStats stats_;
};

template <typename T>
DelayChannel<T>::DelayChannel(DelayChannelOptions options) : options_(options) {
  options_.validate();
  if constexpr (!std::is_copy_constructible_v<T>) {
    if (options_.duplicate_probability > 0.0) {
      throw Error::inOptions("DelayChannelOptions", "duplicate_probability",
                             "must be 0 for a payload type that cannot be copied");
    }
  }
  delay_ns_ = secondsToNs(options_.delay_s);
  base_.jitter_ns = secondsToNs(options_.jitter_s);
  base_.loss_probability = options_.loss_probability;
  base_.allow_reordering = options_.allow_reordering;
  // Rounding to ns is monotonic, so the validated order and disjointness survive it (a window
  // shorter than 1 ns may become empty, which is harmless).
  windows_.reserve(options_.windows.size());
  for (const LinkWindow& w : options_.windows) {
    windows_.push_back(Conditions{.start_ns = secondsToNs(w.start_s),
                                  .end_ns = secondsToNs(w.end_s),
                                  .outage = w.outage,
                                  .jitter_ns = secondsToNs(w.jitter_s),
                                  .loss_probability = w.loss_probability,
                                  .allow_reordering = w.allow_reordering});
  }
  // Hash the seed once, so that nearby seeds start far apart in the stream.
  seed_state_ = detail::splitMix64At(options_.seed, 0);
}

template <typename T>
SendStatus DelayChannel<T>::send(T payload, TimeNs sender_stamp, TimeNs now) {
  const std::lock_guard lock(mutex_);
  if (last_stamp_ && sender_stamp < *last_stamp_) {
    ++stats_.rejected;
    return SendStatus::kRejectedStampNotMonotonic;
  }
  last_stamp_ = sender_stamp;
  const std::uint64_t sequence = next_sequence_++;
  ++stats_.sent;

  const Conditions& link = conditionsAt(now);
  if (link.outage) {
    // Still a sequence number: the receiver sees the gap, as for any loss.
    ++stats_.lost;
    ++stats_.outage_lost;
    return SendStatus::kLostOutage;
  }
  if (detail::unitInterval(draw(sequence, kLossDraw)) < link.loss_probability) {
    ++stats_.lost;
    return SendStatus::kLost;
  }
  const TimeNs deliver_at =
      ordered(detail::saturatingAdd(now, delay_ns_ + jitter(sequence, kJitterDraw, link.jitter_ns)),
              link.allow_reordering);
  if constexpr (std::is_copy_constructible_v<T>) {
    if (detail::unitInterval(draw(sequence, kDuplicateDraw)) < options_.duplicate_probability) {
      const TimeNs own =
          detail::saturatingAdd(now, delay_ns_ + jitter(sequence, kDupJitterDraw, link.jitter_ns));
      schedule(Envelope<T>{payload, sender_stamp, sequence, now,
                           ordered(std::max(own, deliver_at), link.allow_reordering), true});
      ++stats_.duplicated;
    }
  }
  schedule(Envelope<T>{std::move(payload), sender_stamp, sequence, now, deliver_at, false});
  return SendStatus::kQueued;
}

template <typename T>
std::vector<Envelope<T>> DelayChannel<T>::receive(TimeNs now) {
  std::vector<Envelope<T>> due;
  const std::lock_guard lock(mutex_);
  while (!in_flight_.empty() && in_flight_.front().deliver_at <= now) {
    std::pop_heap(in_flight_.begin(), in_flight_.end(), Later{});
    due.push_back(std::move(in_flight_.back()));
    in_flight_.pop_back();
  }
  stats_.delivered += due.size();
  return due;
}

template <typename T>
std::optional<TimeNs> DelayChannel<T>::nextDeliveryTime() const {
  const std::lock_guard lock(mutex_);
  if (in_flight_.empty()) return std::nullopt;
  return in_flight_.front().deliver_at;
}

template <typename T>
std::size_t DelayChannel<T>::inFlight() const {
  const std::lock_guard lock(mutex_);
  return in_flight_.size();
}

template <typename T>
DelayChannelStats DelayChannel<T>::stats() const {
  const std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace sarpd::teleop
