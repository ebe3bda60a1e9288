#pragma once
// The sample of a time-sorted sequence nearest in time to t: one lookup for trajectories,
// fixes, fingerprints and time stamps. Callers disagree on which neighbour wins a tie (each
// keeps the rule its results were made with), so the rule is a parameter.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <optional>

namespace wisp {

/// Which sample wins when t lies exactly halfway between the one before it and the one after.
enum class TimeTie {
  kLater,    ///< the one after t
  kEarlier,  ///< the one before t (of equal stamps before t, the last)
  /// The one before t, and of equal stamps the first: the first index at the least distance,
  /// as numpy's argmin(|stamps − t|) answers.
  kFirstIndex,
};

/// Index of the sample nearest in time to t in `samples`, a random-access range sorted by
/// `time_of(sample)` (non-decreasing); nullopt when it is empty. Before the first sample the
/// first, after the last the last (of equal stamps, the last unless kFirstIndex).
template <typename Range, typename TimeOf>
std::optional<std::size_t> nearest_index_in_time(const Range& samples, double t, TimeOf time_of,
                                                 TimeTie tie) {
  const auto first = std::begin(samples), last = std::end(samples);
  if (first == last) return std::nullopt;
  const auto earlier_than = [&](const auto& sample, double v) { return time_of(sample) < v; };
  const auto after = std::lower_bound(first, last, t, earlier_than);
  if (after == first) return 0;
  auto before = std::prev(after);
  if (tie == TimeTie::kFirstIndex) before = std::lower_bound(first, after, time_of(*before), earlier_than);
  const auto index = [first](auto it) { return static_cast<std::size_t>(std::distance(first, it)); };
  if (after == last) return index(before);
  const double gap_before = t - time_of(*before), gap_after = time_of(*after) - t;
  const bool take_before = tie == TimeTie::kLater ? gap_before < gap_after : gap_before <= gap_after;
  return index(take_before ? before : after);
}

/// The sample nearest in time to t (see nearest_index_in_time), nullptr when there is none.
template <typename Range, typename TimeOf>
auto nearest_in_time(const Range& samples, double t, TimeOf time_of, TimeTie tie)
    -> decltype(&*std::begin(samples)) {
  const std::optional<std::size_t> i = nearest_index_in_time(samples, t, time_of, tie);
  if (!i) return nullptr;
  return &*std::next(std::begin(samples), static_cast<std::ptrdiff_t>(*i));
}

/// As nearest_in_time, nullptr also when the nearest sample is more than max_dt from t.
template <typename Range, typename TimeOf>
auto nearest_in_time_within(const Range& samples, double t, double max_dt, TimeOf time_of,
                            TimeTie tie) -> decltype(&*std::begin(samples)) {
  const auto nearest = nearest_in_time(samples, t, time_of, tie);
  return nearest && std::abs(time_of(*nearest) - t) <= max_dt ? nearest : nullptr;
}

}  // namespace wisp
