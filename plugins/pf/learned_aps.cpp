#include "learned_aps.hpp"

#include <algorithm>

#include "wisp/splitmix.hpp"

namespace wisp::pf {

namespace {
// A particle's own buffer of an AP whose readings never spread (heard along one line only) is
// thinned to its newest half at this many readings, so it cannot grow without bound.
constexpr int kMaxOwnReadings = 64;
}  // namespace

LearnedAps::LearnedAps(const PfOptions& o, uint64_t seed)
    : slam_(o.ap_slam),
      eta_(o.eta),
      seed_(seed),
      per_particle_(o.slam_placement == "particle") {
  init_.dim = 2;
  init_.min_observations = o.slam_min_readings;
  init_.path_loss = {o.ap_slam.p0_prior_dbm, o.eta, o.d0_m};
  init_.min_distance_m = o.min_distance_m;
  init_.height_m = o.ap_height_m;
  init_.max_buffered = 0;
  init_.min_spread_m = o.slam_min_spread_m;
  init_own_ = init_;
  init_own_.min_spread_m = 0;
}

void LearnedAps::queue(const std::string& ap_id, double rssi_dbm, double sigma_db) {
  const auto it = index_.emplace(ap_id, ids_.size());
  if (it.second) {
    ids_.push_back(ap_id);
    starts_.emplace_back();
    waiting_.emplace_back();
  }
  queue_.push_back({it.first->second, rssi_dbm, sigma_db});
  rssi_min_dbm_ = std::min(rssi_min_dbm_, rssi_dbm);
  rssi_max_dbm_ = std::max(rssi_max_dbm_, rssi_dbm);
}

void LearnedAps::wait(const Reading& r, const Eigen::Vector2d& at) {
  std::vector<BufferedReading>& buffer = waiting_[r.ap];
  buffer.push_back({Eigen::Vector3d(at.x(), at.y(), 0.0), r.rssi_dbm, r.sigma_db});
  const std::optional<LandmarkInit> start = initialise_landmark(buffer, true, init_);
  if (!start) return;
  starts_[r.ap] = start_at(*start, int(buffer.size()));
  buffer.clear();
  buffer.shrink_to_fit();
}

std::shared_ptr<const ApBelief> LearnedAps::start_at(const LandmarkInit& start,
                                                     int readings) const {
  auto b = std::make_shared<ApBelief>();
  b->mean = Eigen::Vector3d(start.position.x(), start.position.y(), slam_.p0_prior_dbm);
  const double s2 = slam_.init_sigma_m * slam_.init_sigma_m;
  b->covariance =
      Eigen::Vector3d(s2, s2, slam_.p0_prior_sigma_db * slam_.p0_prior_sigma_db).asDiagonal();
  // A particle's own start may come from readings along one line (a short baseline, a far
  // AP): as uncertain as that geometry leaves it. A shared start waited for a spread instead.
  if (per_particle_ && !start.forced)
    b->covariance.topLeftCorner<2, 2>() += start.covariance.topLeftCorner<2, 2>();
  b->readings = readings;
  return b;
}

double LearnedAps::unmapped_loglik(const Reading& r) const {
  // N(0, σ²) at its peak against 1 / span: log(√(2π) σ / span), never above 0.
  const double peak_width = std::sqrt(2.0 * M_PI) * r.sigma_db;
  return std::log(peak_width / std::max(rssi_max_dbm_ - rssi_min_dbm_, peak_width));
}

void LearnedAps::wait_own(ParticleState& state, size_t particle, const Reading& r, double x,
                          double y) const {
  std::shared_ptr<const OwnReadings>& own = state.waiting[r.ap];
  auto next = std::make_shared<OwnReadings>();
  next->reading = {Eigen::Vector3d(x, y, 0.0), r.rssi_dbm, r.sigma_db};
  next->before = own;
  next->count = own ? own->count + 1 : 1;
  own = std::move(next);
  if (own->count < init_.min_observations) return;
  std::vector<BufferedReading> buffer;
  buffer.reserve(size_t(own->count));
  for (const OwnReadings* n = own.get(); n; n = n->before.get()) buffer.push_back(n->reading);
  std::reverse(buffer.begin(), buffer.end());
  if (std::optional<LandmarkInit> start = initialise_landmark(buffer, true, init_own_)) {
    const PlanarSpread spread = planar_spread(buffer);
    // From one line the AP and its mirror image across it fit alike: half the particles
    // take each, and the readings to come weigh them.
    const uint64_t bit = splitmix64(seed_ ^ splitmix64(uint64_t(particle) * 0x100000001B3ULL + r.ap));
    if (spread.across_m < init_.min_spread_m && (bit & 1)) {
      const Eigen::Vector2d d = start->position.head<2>() - spread.mean;
      const Eigen::Vector2d along = d.dot(spread.direction) * spread.direction;
      start->position.head<2>() = spread.mean + 2.0 * along - d;
    }
    state.beliefs[r.ap] = start_at(*start, int(buffer.size()));
    own.reset();
    return;
  }
  if (own->count < kMaxOwnReadings) return;
  std::shared_ptr<const OwnReadings> kept;  // the newest half, oldest first
  for (size_t k = buffer.size() / 2; k < buffer.size(); ++k) {
    auto n = std::make_shared<OwnReadings>();
    n->reading = buffer[k];
    n->before = kept;
    n->count = kept ? kept->count + 1 : 1;
    kept = std::move(n);
  }
  own = std::move(kept);
}

double LearnedAps::weigh(size_t i, double x, double y, std::vector<PredictedRss>* predicted) {
  ParticleState& state = maps_[i];
  ParticleMap& map = state.beliefs;
  if (map.size() < ids_.size()) map.resize(ids_.size());
  if (per_particle_ && state.waiting.size() < ids_.size()) state.waiting.resize(ids_.size());
  double sum = 0;
  for (const Reading& r : queue_) {
    std::shared_ptr<const ApBelief>& belief = map[r.ap];
    if (!belief && per_particle_) {
      wait_own(state, i, r, x, y);
      sum += unmapped_loglik(r);
      if (predicted) predicted->push_back(PredictedRss{});
      continue;
    }
    if (!belief) belief = starts_[r.ap];
    auto next = std::make_shared<ApBelief>();
    PredictedRss p;
    p.mapped = true;
    sum += update_belief(*belief, x, y, r.rssi_dbm, r.sigma_db, slam_, *next, &p.mean_dbm,
                         &p.variance_db2);
    if (predicted) predicted->push_back(p);
    belief = std::move(next);
  }
  return sum;
}

std::vector<double> LearnedAps::queued_rssi() const {
  std::vector<double> out;
  out.reserve(queue_.size());
  for (const Reading& r : queue_) out.push_back(r.rssi_dbm);
  return out;
}

std::optional<size_t> LearnedAps::index_of(const std::string& ap_id) const {
  const auto it = index_.find(ap_id);
  return it == index_.end() ? std::nullopt : std::optional<size_t>(it->second);
}

const Eigen::Vector3d* LearnedAps::belief_mean(size_t i, size_t ap) const {
  const ApBelief* b = nullptr;
  if (i < maps_.size() && ap < maps_[i].beliefs.size()) b = maps_[i].beliefs[ap].get();
  if (!b && !per_particle_ && ap < starts_.size()) b = starts_[ap].get();
  return b ? &b->mean : nullptr;
}

void LearnedAps::resampled(const std::vector<size_t>& idx) {
  if (maps_.empty()) return;
  std::vector<ParticleState> next(idx.size());
  for (size_t m = 0; m < idx.size(); ++m) next[m] = maps_[idx[m]];
  maps_ = std::move(next);
}

std::vector<LandmarkEstimate> LearnedAps::of_particle(size_t i) const {
  std::vector<LandmarkEstimate> out;
  if (i >= maps_.size()) return out;
  const ParticleMap& map = maps_[i].beliefs;
  for (size_t a = 0; a < map.size(); ++a) {
    const auto& b = map[a];
    if (!b) continue;
    LandmarkEstimate l;
    l.id = ids_[a];
    l.position = Eigen::Vector3d(b->mean.x(), b->mean.y(), 0.0);
    l.covariance = Eigen::Matrix3d::Zero();
    l.covariance.topLeftCorner<2, 2>() = b->covariance.topLeftCorner<2, 2>();
    l.p0_dbm = b->mean.z();
    l.eta = eta_;
    l.observations = b->readings;
    out.push_back(l);
  }
  return out;
}

}  // namespace wisp::pf
