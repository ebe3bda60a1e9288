#include "runtime.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <queue>
#include <set>
#include <sstream>

#include "fusion_policy.hpp"
#include "outputs/output_folder.hpp"
#include "loader.hpp"
#include "progress.hpp"
#include "frame_pools.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"
#include "run_settings.hpp"
#include "wisp/estimator.hpp"
#include "wisp/sensor.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace fs = std::filesystem;

std::shared_ptr<ConfigNode> load_run_config(const std::string& path,
                                            const std::vector<std::string>& overrides) {
  auto root = std::make_shared<ConfigNode>(load_config_file(path));
  for (const auto& o : overrides) apply_override(*root, o);
  if (!root->is_map()) {
    throw ConfigError(root->location.str() +
                      ": expected a map of run settings at the top of the file, found " +
                      (root->is_null() ? std::string("an empty document")
                                       : std::string("a scalar or a list")));
  }
  run_schema().validate(*root, "");
  return root;
}

std::vector<std::string> plugin_paths(const ConfigNode& root) {
  std::vector<std::string> out;
  const ConfigNode* list = root.find("plugin_path");
  if (!list) return out;
  for (const auto& item : list->items) {
    fs::path p(item.scalar);
    if (p.is_relative() && item.location.line > 0)
      p = fs::path(item.location.file).parent_path() / p;
    out.push_back(p.lexically_normal().string());
  }
  return out;
}

namespace {

// The width of the terminal on stderr; $COLUMNS, else 80, when the system cannot say.
size_t terminal_columns() {
  winsize w{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    const long n = std::strtol(c, nullptr, 10);
    if (n > 0 && n < 10000) return static_cast<size_t>(n);
  }
  return 80;
}

const std::vector<std::string> kReservedPluginKeys{"type", "name", "inputs", "enabled"};

struct SensorSlot {
  std::string instance;
  PluginHandle<Sensor> sensor;
  std::set<std::string> inputs;  // empty: every sample the sensor accepts
  size_t index = 0;              // in the `sensors:` list
  size_t samples = 0, measurements = 0;
};

struct SourceSlot {
  std::string instance;
  PluginHandle<Source> source;
  std::string origin;  ///< "sources[0] (type x, path p) at file:line", for messages
};

struct CodecSlot {
  std::string instance;
  PluginHandle<Codec> codec;
};

// An entry of the time-ordered merge: ties break by source order, then arrival order, so the
// merge is deterministic.
struct Pending {
  double t;
  size_t source;
  uint64_t seq;
  bool operator>(const Pending& o) const {
    if (t != o.t) return t > o.t;
    if (source != o.source) return source > o.source;
    return seq > o.seq;
  }
};

std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

}  // namespace

struct Run::Impl {
  RunOptions options;
  std::shared_ptr<ConfigNode> root;
  PluginLoader loader;
  RunRecord record;
  std::string output_dir;
  size_t max_samples = 0;
  LogLevel log_level = LogLevel::kWarning;
  std::set<std::string> groundtruth_streams;  // streams whose poses the ATE compares against

  // Declared after the loader: destroyed before it (each handle also keeps its library).
  std::vector<SourceSlot> sources;
  std::vector<SensorSlot> sensors;
  std::optional<FusionPolicy> fusion;
  std::vector<CodecSlot> codecs;
  std::map<std::string, const Codec*> codec_by_encoding;
  FramePools frame_pools;
  PluginHandle<Estimator> estimator;
  std::string estimator_instance;

  explicit Impl(const RunOptions& o)
      : options(o), root(load_run_config(o.config_path, o.overrides)),
        loader(plugin_paths(*root)) {}

  // Validates one plugin section and creates its instance; config errors are collected so
  // that one run reports every bad section at once.
  template <typename T>
  PluginHandle<T> make(ConfigNode& section, const std::string& path, PluginKind kind,
                       std::string& instance, std::vector<std::string>& errors) {
    const ConfigNode* type = section.find("type");
    if (!section.is_map() || !type || !type->is_scalar() || type->scalar.empty()) {
      errors.push_back(section.location.str() + ": " + path +
                       ": expected a map with a `type:` naming the " + to_string(kind) +
                       " plugin");
      return {};
    }
    const FoundPlugin& plugin = loader.find(type->scalar, kind);
    const ConfigNode* name = section.find("name");
    instance = name && name->is_scalar() && !name->scalar.empty() ? name->scalar : type->scalar;
    const std::string label = path + " (" + type->scalar + ")";
    try {
      plugin.descriptor->schema().validate(section, label, kReservedPluginKeys);
    } catch (const ConfigError& e) {
      errors.push_back(e.what());
      return {};
    }
    const uint64_t seed = derive_seed(record.seed, instance);
    record.plugins.push_back(
        {instance, plugin.descriptor->name, plugin.descriptor->version, kind, plugin.file});
    auto logger = std::make_shared<const Logger>(stderr_log_sink(), instance, log_level);
    return loader.create<T>(plugin, Config(root, &section, path, seed, std::move(logger)));
  }

  // `enabled: false` leaves a sensor out (e.g. a compare variant without WiFi).
  static bool disabled(const ConfigNode& section, const std::string& path,
                       std::vector<std::string>& errors) {
    const ConfigNode* e = section.find("enabled");
    if (!e) return false;
    if (e->is_scalar() && (e->scalar == "true" || e->scalar == "false")) return e->scalar == "false";
    errors.push_back(e->location.str() + ": " + path + ".enabled: expected true or false");
    return false;
  }

  // The run's own keys (run.*, evaluation.*, outputs.*) into the record and the run's state.
  void apply_run_settings(const Config& run) {
    const RunSettings rs = read_run_settings(run);
    record.config_path = options.config_path;
    record.overrides = options.overrides;
    record.command_line = options.command_line;
    record.name = rs.name ? *rs.name : stem_of(options.config_path);
    record.seed = static_cast<uint64_t>(rs.seed);
    max_samples = static_cast<size_t>(rs.max_samples);
    log_level = parse_log_level(rs.log_level);
    output_dir = choose_output_folder(
        !options.output_dir.empty() ? options.output_dir
                                    : (rs.output ? *rs.output : "out/" + record.name),
        /*chosen_by_user=*/!options.output_dir.empty(), options.replace_output);

    record.ate_options.alignment = parse_alignment(rs.align);
    record.ate_options.max_time_diff_s = rs.max_time_diff_s;
    record.rpe_options.delta = rs.rpe_delta;
    record.rpe_options.unit = parse_delta_unit(rs.rpe_unit);
    record.rpe_options.max_time_diff_s = record.ate_options.max_time_diff_s;
    record.rpe_enabled = record.rpe_options.delta > 0;
    record.plots = rs.plots;
    for (const auto& f : rs.formats) {
      if (f != "kitti" && f != "euroc")
        run.fail("outputs.formats", "expected kitti or euroc (TUM is always written), found '" +
                                        f + "'");
      record.trajectory_formats.push_back(f);
    }
    groundtruth_streams.insert(rs.groundtruth_streams.begin(), rs.groundtruth_streams.end());
  }

  // Records an instance name; a second use of one is an error naming the section.
  static void claim_instance(const std::string& instance, const ConfigNode& section,
                             const std::string& path, std::set<std::string>& instances,
                             std::vector<std::string>& errors) {
    if (!instance.empty() && !instances.insert(instance).second)
      errors.push_back(section.location.str() + ": " + path + ": instance name '" + instance +
                       "' is used twice; give one of them another `name:`");
  }

  // How a source is named in messages: its index, type, file and where it was configured.
  static std::string origin_of(const ConfigNode& section, const std::string& path) {
    std::string origin = path;
    if (const ConfigNode* type = section.find("type"); type && type->is_scalar())
      origin += " (type " + type->scalar;
    for (const char* key : {"path", "file"})
      if (const ConfigNode* file = section.find(key); file && file->is_scalar())
        origin += std::string(", ") + key + " '" + file->scalar + "'";
    if (origin != path) origin += ")";
    if (!section.location.str().empty()) origin += " at " + section.location.str();
    return origin;
  }

  void build_sources(std::set<std::string>& instances, std::vector<std::string>& errors) {
    ConfigNode* list = root->find("sources");
    if (list->items.empty())
      errors.push_back(list->location.str() + ": sources: expected at least one source");
    for (size_t i = 0; i < list->items.size(); ++i) {
      const std::string path = "sources[" + std::to_string(i) + "]";
      SourceSlot slot;
      slot.source = make<Source>(list->items[i], path, PluginKind::kSource, slot.instance, errors);
      claim_instance(slot.instance, list->items[i], path, instances, errors);
      slot.origin = origin_of(list->items[i], path);
      if (slot.source) sources.push_back(std::move(slot));
    }
  }

  void build_codecs(std::set<std::string>& instances, std::vector<std::string>& errors) {
    ConfigNode* list = root->find("codecs");
    for (size_t i = 0; i < list->items.size(); ++i) {
      const std::string path = "codecs[" + std::to_string(i) + "]";
      CodecSlot slot;
      slot.codec = make<Codec>(list->items[i], path, PluginKind::kCodec, slot.instance, errors);
      claim_instance(slot.instance, list->items[i], path, instances, errors);
      if (slot.codec) {
        codec_by_encoding[slot.codec->encoding()] = slot.codec.get();
        codecs.push_back(std::move(slot));
      }
    }
  }

  void build_sensors(std::set<std::string>& instances, std::vector<std::string>& errors) {
    ConfigNode* list = root->find("sensors");
    for (size_t i = 0; i < list->items.size(); ++i) {
      const std::string path = "sensors[" + std::to_string(i) + "]";
      SensorSlot slot;
      ConfigNode& section = list->items[i];
      if (disabled(section, path, errors)) continue;
      slot.index = i;
      slot.sensor = make<Sensor>(section, path, PluginKind::kSensor, slot.instance, errors);
      claim_instance(slot.instance, section, path, instances, errors);
      if (!slot.sensor) continue;
      if (const ConfigNode* inputs = section.find("inputs")) {
        if (inputs->is_scalar()) {
          slot.inputs.insert(inputs->scalar);
        } else if (inputs->is_sequence()) {
          for (const auto& s : inputs->items) slot.inputs.insert(s.scalar);
        } else {
          errors.push_back(inputs->location.str() + ": " + path +
                           ".inputs: expected a stream name or a list of stream names");
        }
      }
      sensors.push_back(std::move(slot));
    }
  }

  // Every plugin of the config made (each bad section reported at once), the fusion policy
  // and the streams checked.
  void build() {
    const Config run(root, root.get(), "", 0);
    apply_run_settings(run);
    std::vector<std::string> errors;
    std::set<std::string> instances;  // every instance name given
    build_sources(instances, errors);
    build_codecs(instances, errors);
    build_sensors(instances, errors);
    std::set<std::string> sensor_names;
    for (const auto& slot : sensors) sensor_names.insert(slot.instance);
    fusion.emplace(run, sensor_names, errors);
    estimator = make<Estimator>(*root->find("estimator"), "estimator", PluginKind::kEstimator,
                                estimator_instance, errors);
    claim_instance(estimator_instance, *root->find("estimator"), "estimator", instances, errors);
    // Stream names can only be checked when every source was created.
    if (sources.size() == root->find("sources")->items.size()) check_streams(errors);
    if (!errors.empty()) {
      std::ostringstream msg;
      for (size_t i = 0; i < errors.size(); ++i) msg << (i ? "\n" : "") << errors[i];
      throw ConfigError(msg.str());
    }
    record.config_yaml = to_yaml(*root);
  }

  // Stream names must be unique, and every sensor input must name a stream that exists.
  void check_streams(std::vector<std::string>& errors) {
    std::map<std::string, std::string> owner;
    for (const auto& s : sources)
      for (const auto& info : s.source->streams()) {
        auto [it, fresh] = owner.emplace(info.name, s.instance);
        if (!fresh)
          errors.push_back("sources: stream '" + info.name + "' is yielded by both '" +
                           it->second + "' and '" + s.instance + "'; rename one");
      }
    ConfigNode* list = root->find("sensors");
    for (const auto& slot : sensors)
      for (const auto& in : slot.inputs)
        if (!owner.count(in)) {
          std::string known;
          for (const auto& [name, src] : owner) known += (known.empty() ? "" : ", ") + name;
          const ConfigNode* inputs = list->items[slot.index].find("inputs");
          errors.push_back((inputs ? inputs->location.str() : list->location.str()) +
                           ": sensors[" + std::to_string(slot.index) + "].inputs: no source " +
                           "yields a stream '" + in + "'; the streams are: " + known);
        }
  }

  void decode_images(Sample& sample) {
    auto* frame = std::get_if<RgbdFrame>(&sample.payload);
    if (!frame) return;
    int which = 0;
    for (Image* image : {&frame->color, &frame->depth}) {
      ++which;
      if (!image->encoded()) continue;
      auto it = codec_by_encoding.find(image->encoding);
      if (it == codec_by_encoding.end()) {
        throw ConfigError("stream '" + sample.stream + "' carries '" + image->encoding +
                          "'-encoded images, but no codec for '" + image->encoding +
                          "' is configured: add it under `codecs:`");
      }
      Image& slot = frame_pools.slot(sample.stream, which);
      it->second->decode_into(*image, slot);
      *image = slot;  // shares the slot's pixels until the sample is gone
    }
  }

  // Decodes the sample's images; false when a live source's frame cannot be decoded (it is
  // dropped and counted: a network stream cannot be read again). In a file it stays an error.
  bool decode_or_drop(Sample& sample, const SourceSlot& from, std::ostream& log) {
    const auto where = [&] {
      std::ostringstream w;
      w << "source '" << from.instance << "', stream '" << sample.stream << "' at t=" << sample.t
        << " s";
      return w.str();
    };
    try {
      decode_images(sample);
      return true;
    } catch (const DataError& e) {
      if (!from.source->live()) throw DataError(where() + ": " + e.what());
      constexpr size_t kWarnings = 10;  // then only counted, so a broken stream cannot flood
      if (++record.frames_undecodable <= kWarnings)
        log << "warning: " << where() << ": dropped an undecodable frame: " << e.what()
            << (record.frames_undecodable == kWarnings ? " (further ones are only counted)" : "")
            << "\n";
      return false;
    }
  }

  // Runs the sensors that want `sample`; `saw` receives them (for after_update()).
  void dispatch(const Sample& sample, SensorOutput& out, std::vector<SensorSlot*>& saw) {
    for (auto& slot : sensors) {
      if (!slot.inputs.empty() && !slot.inputs.count(sample.stream)) continue;
      if (!slot.sensor->accepts(sample)) continue;
      saw.push_back(&slot);
      const size_t before = out.measurements.size();
      const size_t health_before = out.health.size();
      slot.sensor->process(sample, *estimator, out);
      ++slot.samples;
      slot.measurements += out.measurements.size() - before;
      const std::vector<HealthReport> fresh(out.health.begin() + health_before, out.health.end());
      auto& health = record.health[slot.instance];
      health.insert(health.end(), fresh.begin(), fresh.end());
      fusion->on_health(slot.instance, fresh);
      // Every other sensor sees what this one measured (e.g. vision keeps the WiFi fix of
      // each keyframe); the fusion policy then decides what reaches the estimator.
      for (size_t i = before; i < out.measurements.size(); ++i)
        for (auto& other : sensors)
          if (&other != &slot) other.sensor->observe(slot.instance, out.measurements[i]);
      size_t kept = before;
      for (size_t i = before; i < out.measurements.size(); ++i) {
        if (!fusion->pass(slot.instance, out.measurements[i])) continue;
        if (kept != i) out.measurements[kept] = std::move(out.measurements[i]);  // no self-move
        ++kept;
      }
      out.measurements.resize(kept);
    }
  }

  void feed(SensorOutput& out) {
    if (out.measurements.empty()) return;
    // Sensors may emit out of order within one step; the estimator wants time order.
    std::stable_sort(out.measurements.begin(), out.measurements.end(),
                     [](const Measurement& a, const Measurement& b) {
                       return measurement_time(a) < measurement_time(b);
                     });
    for (const auto& m : out.measurements) estimator->add(m);
    estimator->update();
    const double ev = estimator->smallest_eigenvalue();
    if (std::isfinite(ev))
      record.estimator_eigenvalues.emplace_back(measurement_time(out.measurements.back()), ev);
  }

  // The progress line: the samples the sources say they hold (when all of them say), and
  // the sensors' own status on a terminal.
  std::unique_ptr<Progress> make_progress(std::ostream& log) {
    std::optional<size_t> total;
    size_t known = 0;
    bool all_known = true;
    for (auto& s : sources) {
      const auto hint = s.source->size_hint();
      if (hint) known += *hint; else all_known = false;
    }
    if (all_known) total = known;
    if (max_samples > 0) total = total ? std::min(*total, max_samples) : max_samples;
    const bool tty = ::isatty(STDERR_FILENO) == 1 && &log == &std::cerr;
    auto progress = std::make_unique<Progress>(log, options.quiet, tty, total);
    if (tty) {
      progress->set_width(terminal_columns());
      progress->set_sensor_status([this] {
        std::string all;
        for (const auto& slot : sensors) {
          const std::string st = slot.sensor->status();
          if (st.empty()) continue;
          all += (all.empty() ? "" : " | ") + slot.instance + ": " + st;
        }
        return all;
      });
    }
    return progress;
  }

  // The sources' samples merged into one stream by time (ties: the source listed first, then
  // the order they came in). Each source holds one sample at the head of the queue.
  class SampleMerge {
   public:
    SampleMerge(std::vector<SourceSlot>& sources, RunRecord& record)
        : sources_(sources),
          record_(record),
          head_(sources.size()),
          last_t_(sources.size(), -std::numeric_limits<double>::infinity()) {
      for (size_t i = 0; i < sources_.size(); ++i) pull(i);
      // A source with nothing to give would produce an empty run that looks like a success.
      for (size_t i = 0; i < sources_.size(); ++i)
        if (!head_[i])
          throw DataError("no samples from source '" + sources_[i].instance + "', " +
                          sources_[i].origin +
                          ": expected at least one (does its data file hold only a header?)");
    }
    bool empty() const { return queue_.empty(); }
    /// Takes the earliest sample; its source gives its next one at pull(source).
    Sample pop(size_t* source) {
      const Pending p = queue_.top();
      queue_.pop();
      *source = p.source;
      return std::move(*head_[p.source]);
    }
    void pull(size_t i) {
      head_[i] = sources_[i].source->next();
      if (!head_[i]) return;
      if (!std::isfinite(head_[i]->t))
        throw DataError("source '" + sources_[i].instance + "' yielded a sample with time " +
                        std::to_string(head_[i]->t) + " on stream '" + head_[i]->stream + "'");
      if (head_[i]->t < last_t_[i]) {
        // A live source may hand on a measurement that arrived late (a WiFi scan after the
        // frames around it): it goes to the sensors now and the estimator places it by its
        // time (the graph) or says what it does (EKF, PF). From a file it is a broken input.
        if (!sources_[i].source->live())
          throw DataError("source '" + sources_[i].instance + "' yielded t=" +
                          std::to_string(head_[i]->t) + " after t=" + std::to_string(last_t_[i]) +
                          ": samples of a source must be in time order");
        ++record_.late_samples;
      }
      last_t_[i] = std::max(last_t_[i], head_[i]->t);
      queue_.push({head_[i]->t, i, seq_++});
    }

   private:
    std::vector<SourceSlot>& sources_;
    RunRecord& record_;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> queue_;
    std::vector<std::optional<Sample>> head_;
    std::vector<double> last_t_;
    uint64_t seq_ = 0;
  };

  // One decoded sample through the sensors and into the estimator, and what the record keeps
  // of it. `saw` is scratch space reused from step to step.
  void step(const Sample& sample, std::vector<SensorSlot*>& saw) {
    if (const auto* gt = sample.as<GroundTruthSample>())
      if (groundtruth_streams.count(sample.stream))
        record.groundtruth.push_back({sample.t, gt->pose});
    SensorOutput out;
    saw.clear();
    dispatch(sample, out, saw);
    feed(out);
    for (SensorSlot* slot : saw) slot->sensor->after_update(sample, *estimator);
    if (!out.measurements.empty())
      if (auto pose = estimator->latest_pose())
        if (record.online.empty() || pose->t > record.online.back().t)
          record.online.push_back(*pose);
  }

  // The sensors' last measurements, then the estimator's final solve.
  void finish_plugins() {
    SensorOutput out;
    for (auto& slot : sensors) {
      const size_t before = out.measurements.size();
      slot.sensor->finish(*estimator, out);
      slot.measurements += out.measurements.size() - before;
    }
    feed(out);
    estimator->finish();
  }

  // What the run produced, into the record: trajectory, landmarks, each plugin's metrics.
  void collect_results() {
    record.estimate = estimator->trajectory();
    record.landmarks = estimator->landmarks();
    for (auto& slot : sensors) {
      std::vector<LandmarkEstimate> mapped = slot.sensor->mapped_landmarks();
      if (!mapped.empty()) record.sensor_landmarks[slot.instance] = std::move(mapped);
    }
    for (auto& s : sources) {
      auto gt = s.source->groundtruth_landmarks();
      record.groundtruth_landmarks.insert(record.groundtruth_landmarks.end(), gt.begin(),
                                          gt.end());
      record.plugin_metrics[s.instance] = s.source->metrics();
      const auto spans = s.source->marked_spans();
      record.marked_spans.insert(record.marked_spans.end(), spans.begin(), spans.end());
    }
    for (auto& s : sensors) {
      record.plugin_metrics[s.instance] = s.sensor->metrics();
      record.sensor_counts[s.instance] = {s.samples, s.measurements};
    }
    for (auto& c : codecs) record.plugin_metrics[c.instance] = c.codec->metrics();
    record.plugin_metrics[estimator_instance] = estimator->metrics();
    if (fusion->active()) record.plugin_metrics["fusion"] = fusion->metrics();
    if (fusion->gates_on_degeneracy()) {
      record.fusion_primary = fusion->primary();
      record.fusion_threshold = fusion->threshold();
    }
  }

  // Merge, step each sample, finish, record.
  void execute(std::ostream& log) {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    const std::unique_ptr<Progress> progress = make_progress(log);
    SampleMerge merge(sources, record);
    std::vector<SensorSlot*> saw;
    while (!merge.empty() && (max_samples == 0 || record.samples < max_samples)) {
      size_t from = 0;
      Sample sample = merge.pop(&from);
      const auto t0 = Clock::now();
      if (decode_or_drop(sample, sources[from], log)) {
        step(sample, saw);
        record.step_ms.push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        ++record.samples;
        progress->update(record.samples, sample.t);
      }
      merge.pull(from);
    }
    finish_plugins();
    progress->finish();
    collect_results();
    record.runtime_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  }

  // start() every plugin, and stop() the started ones in reverse order whatever happens.
  void with_lifecycle(const std::function<void()>& body) {
    std::vector<Plugin*> started;
    auto stop_all = [&] {
      for (auto it = started.rbegin(); it != started.rend(); ++it) (*it)->stop();
    };
    try {
      auto start = [&](Plugin* p) {
        p->start();
        started.push_back(p);
      };
      start(estimator.get());
      for (auto& c : codecs) start(c.codec.get());
      for (auto& s : sensors) start(s.sensor.get());
      for (auto& s : sources) start(s.source.get());
      body();
    } catch (...) {
      try {
        stop_all();
      } catch (...) {
        // The original error is the one to report.
      }
      throw;
    }
    stop_all();
  }
};

Run::Run(const RunOptions& options) : impl_(std::make_unique<Impl>(options)) { impl_->build(); }

Run::~Run() = default;

RunRecord Run::execute(std::ostream& log) {
  impl_->with_lifecycle([&] { impl_->execute(log); });
  return impl_->record;
}

const std::string& Run::output_dir() const { return impl_->output_dir; }

}  // namespace wisp
