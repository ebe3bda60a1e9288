#include "learned_aps.hpp"

namespace wisp::pf {

LearnedAps::LearnedAps(const PfOptions& o) : slam_(o.ap_slam), eta_(o.eta) {
  init_.dim = 2;
  init_.min_observations = o.slam_min_readings;
  init_.path_loss = {o.ap_slam.p0_prior_dbm, o.eta, o.d0_m};
  init_.min_distance_m = o.min_distance_m;
  init_.height_m = o.ap_height_m;
  init_.max_buffered = 0;
  init_.min_spread_m = o.slam_min_spread_m;
}

void LearnedAps::queue(const std::string& ap_id, double rssi_dbm, double sigma_db) {
  const auto it = index_.emplace(ap_id, ids_.size());
  if (it.second) {
    ids_.push_back(ap_id);
    starts_.emplace_back();
    waiting_.emplace_back();
  }
  queue_.push_back({it.first->second, rssi_dbm, sigma_db});
}

void LearnedAps::wait(const Reading& r, const Eigen::Vector2d& at) {
  std::vector<BufferedReading>& buffer = waiting_[r.ap];
  buffer.push_back({Eigen::Vector3d(at.x(), at.y(), 0.0), r.rssi_dbm, r.sigma_db});
  const std::optional<LandmarkInit> start = initialise_landmark(buffer, true, init_);
  if (!start) return;
  ApBelief b;
  b.mean = Eigen::Vector3d(start->position.x(), start->position.y(), slam_.p0_prior_dbm);
  const double s2 = slam_.init_sigma_m * slam_.init_sigma_m;
  b.covariance =
      Eigen::Vector3d(s2, s2, slam_.p0_prior_sigma_db * slam_.p0_prior_sigma_db).asDiagonal();
  b.readings = int(buffer.size());
  starts_[r.ap] = std::make_shared<const ApBelief>(b);
  buffer.clear();
  buffer.shrink_to_fit();
}

double LearnedAps::weigh(size_t i, double x, double y) {
  ParticleMap& map = maps_[i];
  if (map.size() < ids_.size()) map.resize(ids_.size());
  double sum = 0;
  for (const Reading& r : queue_) {
    std::shared_ptr<const ApBelief>& belief = map[r.ap];
    if (!belief) belief = starts_[r.ap];
    auto next = std::make_shared<ApBelief>();
    sum += update_belief(*belief, x, y, r.rssi_dbm, r.sigma_db, slam_, *next);
    belief = std::move(next);
  }
  return sum;
}

void LearnedAps::resampled(const std::vector<size_t>& idx) {
  if (maps_.empty()) return;
  std::vector<ParticleMap> next(idx.size());
  for (size_t m = 0; m < idx.size(); ++m) next[m] = maps_[idx[m]];
  maps_ = std::move(next);
}

std::vector<LandmarkEstimate> LearnedAps::of_particle(size_t i) const {
  std::vector<LandmarkEstimate> out;
  if (i >= maps_.size()) return out;
  for (size_t a = 0; a < maps_[i].size(); ++a) {
    const auto& b = maps_[i][a];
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
