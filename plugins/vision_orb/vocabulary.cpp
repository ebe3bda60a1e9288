#include "vocabulary.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "frame.hpp"
#include "wisp/error.hpp"
#include "wisp/limits.hpp"
#include "wisp/splitmix.hpp"

namespace wisp::vision {
namespace {

constexpr char kMagic[8] = {'W', 'I', 'S', 'P', 'B', 'O', 'W', '1'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 8 + 5 * 4;
constexpr size_t kNodeBytes = 4 + 1 + 32 + 4;
constexpr size_t kMaxNodes = 20'000'000;  // far above any sane vocabulary (10^6 words)

double uniform01(uint64_t& s) { return (splitmix64_next(s) >> 11) * (1.0 / 9007199254740992.0); }

uint64_t fnv1a(const uint8_t* p, size_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

void put_u32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void put_u64(std::vector<uint8_t>& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
uint32_t get_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t get_u64(const uint8_t* p) { return uint64_t(get_u32(p)) | uint64_t(get_u32(p + 4)) << 32; }
float get_f32(const uint8_t* p) {
  const uint32_t u = get_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t f32_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// Bitwise majority of a set of descriptors (ties give 0, as DBoW2's binary mean does).
void majority(const std::vector<const uint8_t*>& d, const std::vector<int>& members, uint8_t* out) {
  int counts[256] = {0};
  for (int m : members) {
    const uint8_t* p = d[m];
    for (int byte = 0; byte < 32; ++byte) {
      const uint8_t v = p[byte];
      if (!v) continue;
      for (int bit = 0; bit < 8; ++bit) counts[byte * 8 + bit] += (v >> (7 - bit)) & 1;
    }
  }
  const int half = static_cast<int>(members.size());
  for (int byte = 0; byte < 32; ++byte) {
    uint8_t v = 0;
    for (int bit = 0; bit < 8; ++bit)
      if (2 * counts[byte * 8 + bit] > half) v |= uint8_t(1u << (7 - bit));
    out[byte] = v;
  }
}

[[noreturn]] void fail(const std::string& path, size_t offset, const std::string& what) {
  throw DataError(path + ": byte " + std::to_string(offset) + ": " + what);
}

using Centre = std::array<uint8_t, 32>;

Centre centre_of(const uint8_t* desc) {
  Centre c;
  std::memcpy(c.data(), desc, 32);
  return c;
}

int nearest_centre(const uint8_t* desc, const std::vector<Centre>& centres) {
  int best = std::numeric_limits<int>::max(), bi = 0;
  for (size_t c = 0; c < centres.size(); ++c) {
    const int d = hamming(desc, centres[c].data());
    if (d < best) best = d, bi = static_cast<int>(c);
  }
  return bi;
}

// Seeded k-means++: k centres among the descriptors, each drawn with probability ∝ its squared
// distance to the nearest centre so far (fewer when every remaining descriptor is a centre).
std::vector<Centre> seed_centres(const std::vector<const uint8_t*>& descs, int k, uint64_t& rng) {
  const size_t n = descs.size();
  std::vector<Centre> centres;
  std::vector<double> d2(n, std::numeric_limits<double>::max());
  auto add_centre = [&](size_t i) {
    centres.push_back(centre_of(descs[i]));
    for (size_t j = 0; j < n; ++j) {
      const double d = hamming(descs[j], centres.back().data());
      d2[j] = std::min(d2[j], d * d);
    }
  };
  add_centre(splitmix64_next(rng) % n);
  while (static_cast<int>(centres.size()) < k) {
    double total = 0;
    for (double v : d2) total += v;
    if (total <= 0) break;  // every remaining descriptor equals a centre
    double r = uniform01(rng) * total;
    size_t pick = n - 1;
    for (size_t j = 0; j < n; ++j) {
      r -= d2[j];
      if (r < 0) {
        pick = j;
        break;
      }
    }
    if (d2[pick] <= 0) continue;  // rounding at the end of the range: draw again
    add_centre(pick);
  }
  return centres;
}

// k-medians (k-majority) iterations from `centres`; `assign` gets each descriptor's final
// centre. Empty clusters are dropped.
void k_medians(const std::vector<const uint8_t*>& descs, int max_iterations,
               std::vector<Centre>& centres, std::vector<int>& assign) {
  const size_t n = descs.size();
  std::vector<int> prev(n, -1);
  for (int it = 0; it < max_iterations; ++it) {
    for (size_t j = 0; j < n; ++j) assign[j] = nearest_centre(descs[j], centres);
    if (assign == prev) break;
    prev = assign;
    std::vector<std::vector<int>> members(centres.size());
    for (size_t j = 0; j < n; ++j) members[assign[j]].push_back(static_cast<int>(j));
    std::vector<Centre> kept;
    for (size_t c = 0; c < centres.size(); ++c) {
      if (members[c].empty()) continue;
      Centre m;
      majority(descs, members[c], m.data());
      kept.push_back(m);
    }
    centres.swap(kept);
  }
  for (size_t j = 0; j < n; ++j) assign[j] = nearest_centre(descs[j], centres);
}

}  // namespace

void Vocabulary::build_node(uint32_t node, const std::vector<const uint8_t*>& descs, int level,
                            const VocabularyOptions& o, uint64_t& rng) {
  const size_t n = descs.size();
  if (n == 0) return;
  // Centres: every descriptor when there are no more than k, else seeded k-means++ refined.
  std::vector<Centre> centres;
  std::vector<int> assign(n, 0);
  if (static_cast<int>(n) <= o.branching) {
    for (size_t i = 0; i < n; ++i) {
      centres.push_back(centre_of(descs[i]));
      assign[i] = static_cast<int>(i);
    }
  } else {
    centres = seed_centres(descs, o.branching, rng);
    k_medians(descs, o.max_iterations, centres, assign);
  }
  std::vector<std::vector<const uint8_t*>> groups(centres.size());
  for (size_t j = 0; j < n; ++j) groups[assign[j]].push_back(descs[j]);
  std::vector<uint32_t> kids;
  for (size_t c = 0; c < centres.size(); ++c) {
    if (groups[c].empty()) continue;
    Node child;
    child.parent = node;
    std::memcpy(child.desc, centres[c].data(), 32);
    child.level = static_cast<uint8_t>(level + 1);
    nodes_.push_back(child);
    const uint32_t id = static_cast<uint32_t>(nodes_.size() - 1);
    nodes_[node].children.push_back(id);
    kids.push_back(id);
  }
  // Breadth-first numbering is not needed for correctness (save() renumbers), depth-first
  // recursion keeps the memory of the partition small.
  size_t g = 0;
  for (size_t c = 0; c < centres.size(); ++c) {
    if (groups[c].empty()) continue;
    const uint32_t id = kids[g++];
    if (level + 1 < depth_ && groups[c].size() > 1) build_node(id, groups[c], level + 1, o, rng);
  }
}

void Vocabulary::index_words() {
  words_.clear();
  for (auto& n : nodes_) n.word = -1;
  // Words in breadth-first order of the leaves: the same ids after save() and load().
  std::vector<uint32_t> queue{0};
  for (size_t i = 0; i < queue.size(); ++i) {
    Node& n = nodes_[queue[i]];
    if (queue[i] != 0 && n.children.empty()) {
      n.word = static_cast<int32_t>(words_.size());
      words_.push_back(queue[i]);
    }
    for (uint32_t c : n.children) queue.push_back(c);
  }
}

Vocabulary Vocabulary::train(const std::vector<cv::Mat>& images, const VocabularyOptions& o,
                             uint64_t seed) {
  if (o.branching < 2 || o.branching > 64 || o.depth < 1 || o.depth > 6)
    throw Error("Vocabulary::train: expected branching in [2, 64] and depth in [1, 6], found " +
                    std::to_string(o.branching) + " and " + std::to_string(o.depth),
                kExitUsage);
  Vocabulary v;
  v.k_ = o.branching;
  v.depth_ = o.depth;
  v.nodes_.emplace_back();
  std::vector<const uint8_t*> all;
  for (const cv::Mat& m : images) {
    if (m.empty()) continue;
    if (m.type() != CV_8U || m.cols != 32)
      throw Error("Vocabulary::train: expected N x 32 CV_8U descriptors", kExitUsage);
    for (int r = 0; r < m.rows; ++r) all.push_back(m.ptr<uint8_t>(r));
  }
  uint64_t rng = seed;
  v.build_node(0, all, 0, o, rng);
  // Renumber breadth first (the order save() writes), then index the words.
  std::vector<uint32_t> order{0};
  for (size_t i = 0; i < order.size(); ++i)
    for (uint32_t c : v.nodes_[order[i]].children) order.push_back(c);
  std::vector<uint32_t> new_id(v.nodes_.size());
  for (size_t i = 0; i < order.size(); ++i) new_id[order[i]] = static_cast<uint32_t>(i);
  std::vector<Node> renum(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    Node n = v.nodes_[order[i]];
    n.parent = i == 0 ? 0 : new_id[n.parent];
    for (uint32_t& c : n.children) c = new_id[c];
    renum[i] = n;
  }
  v.nodes_.swap(renum);
  v.index_words();
  // IDF: log(images / images containing the word).
  std::vector<int> docs(v.words_.size(), 0);
  std::vector<int> seen(v.words_.size(), -1);
  int n_images = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].empty()) continue;
    ++n_images;
    for (int r = 0; r < images[i].rows; ++r) {
      const WordId w = v.word(images[i].ptr<uint8_t>(r));
      if (seen[w] != static_cast<int>(i)) seen[w] = static_cast<int>(i), ++docs[w];
    }
  }
  for (size_t w = 0; w < v.words_.size(); ++w)
    v.nodes_[v.words_[w]].weight =
        docs[w] > 0 ? static_cast<float>(std::log(double(n_images) / docs[w])) : 0.f;
  return v;
}

WordId Vocabulary::word(const uint8_t* d, NodeId* node, int levels_up) const {
  uint32_t cur = 0;
  const int fv_level = std::max(1, depth_ - levels_up);
  if (node) *node = 0;
  if (words_.empty()) return 0;  // an empty vocabulary has no words; transform() checks first
  while (!nodes_[cur].children.empty()) {
    int best = std::numeric_limits<int>::max();
    uint32_t bi = nodes_[cur].children.front();
    for (uint32_t c : nodes_[cur].children) {
      const int dist = hamming(d, nodes_[c].desc);
      if (dist < best) best = dist, bi = c;
    }
    cur = bi;
    if (node && nodes_[cur].level <= fv_level) *node = cur;
  }
  return static_cast<WordId>(nodes_[cur].word);
}

void Vocabulary::transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector* fv,
                           int fv_levels_up) const {
  bow.clear();
  if (fv) fv->clear();
  if (empty() || descriptors.empty()) return;
  std::vector<std::pair<WordId, double>> acc;
  std::vector<std::pair<NodeId, int>> feats;
  acc.reserve(descriptors.rows);
  for (int r = 0; r < descriptors.rows; ++r) {
    NodeId node = 0;
    const WordId w = word(descriptors.ptr<uint8_t>(r), fv ? &node : nullptr, fv_levels_up);
    const double idf = nodes_[words_[w]].weight;
    if (idf > 0) acc.emplace_back(w, idf);
    if (fv) feats.emplace_back(node, r);
  }
  std::sort(acc.begin(), acc.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  double total = 0;
  for (const auto& [w, x] : acc) {
    if (!bow.empty() && bow.back().first == w) bow.back().second += x;
    else bow.emplace_back(w, x);
    total += x;
  }
  if (total > 0)
    for (auto& e : bow) e.second /= total;
  if (fv) {
    std::sort(feats.begin(), feats.end());
    for (const auto& [node, i] : feats) {
      if (fv->empty() || fv->back().first != node) fv->emplace_back(node, std::vector<int>{});
      fv->back().second.push_back(i);
    }
  }
}

BowVector Vocabulary::transform(const cv::Mat& descriptors) const {
  BowVector b;
  transform(descriptors, b);
  return b;
}

double Vocabulary::score(const BowVector& a, const BowVector& b) {
  // For L1-normalised a and b: 1 − ½‖a − b‖₁ = Σ over shared words of min(a_i, b_i).
  double s = 0;
  auto i = a.begin(), j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->first < j->first) ++i;
    else if (j->first < i->first) ++j;
    else s += std::min(i->second, j->second), ++i, ++j;
  }
  return s;
}

bool Vocabulary::operator==(const Vocabulary& o) const {
  if (k_ != o.k_ || depth_ != o.depth_ || nodes_.size() != o.nodes_.size() || words_ != o.words_)
    return false;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Node &a = nodes_[i], &b = o.nodes_[i];
    if (a.parent != b.parent || a.children != b.children || a.word != b.word ||
        f32_bits(a.weight) != f32_bits(b.weight) || std::memcmp(a.desc, b.desc, 32) != 0)
      return false;
  }
  return true;
}

void Vocabulary::save(const std::string& path) const {
  std::vector<uint8_t> b(kMagic, kMagic + 8);
  put_u32(b, kVersion);
  put_u32(b, static_cast<uint32_t>(k_));
  put_u32(b, static_cast<uint32_t>(depth_));
  put_u32(b, static_cast<uint32_t>(nodes_.size()));
  put_u32(b, static_cast<uint32_t>(words_.size()));
  // nodes_ is in breadth-first order already (train() and load() keep it so).
  for (size_t i = 1; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    put_u32(b, n.parent);
    b.push_back(n.children.empty() ? 1 : 0);
    b.insert(b.end(), n.desc, n.desc + 32);
    put_u32(b, f32_bits(n.children.empty() ? n.weight : 0.f));
  }
  put_u64(b, fnv1a(b.data(), b.size()));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw Error(path + ": cannot open for writing", kExitFailure);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!f) throw Error(path + ": write failed", kExitFailure);
}

Vocabulary Vocabulary::load(const std::string& path) {
  // Bounded like every whole-file read: a device or FIFO is refused, a huge file is refused
  // by its size before anything is read (it used to be read whole, whatever its size).
  std::string text;
  const std::string problem = read_input_file(path, &text, kMaxModelFileBytes);
  if (!problem.empty()) throw DataError(path + ": " + problem + " (the ORB vocabulary)");
  const auto* b = reinterpret_cast<const uint8_t*>(text.data());
  const size_t size = text.size();
  auto need = [&](size_t offset, size_t n, const char* what) {
    if (offset + n > size)
      fail(path, size, std::string("truncated: expected ") + what + " (" + std::to_string(n) +
                           " bytes at byte " + std::to_string(offset) + "), file ends at byte " +
                           std::to_string(size));
  };
  need(0, 8, "the magic \"WISPBOW1\"");
  if (std::memcmp(b, kMagic, 8) != 0) fail(path, 0, "not a wisp ORB vocabulary (bad magic)");
  need(8, kHeaderBytes - 8, "the header");
  const uint32_t version = get_u32(&b[8]), k = get_u32(&b[12]), depth = get_u32(&b[16]),
                 count = get_u32(&b[20]), words = get_u32(&b[24]);
  if (version != kVersion)
    fail(path, 8, "version " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  if (k < 2 || k > 64) fail(path, 12, "branching " + std::to_string(k) + ", expected 2..64");
  if (depth < 1 || depth > 6) fail(path, 16, "depth " + std::to_string(depth) + ", expected 1..6");
  if (count < 2 || count > kMaxNodes)
    fail(path, 20, "node count " + std::to_string(count) + ", expected 2.." + std::to_string(kMaxNodes));
  if (words < 1 || words >= count)
    fail(path, 24, "word count " + std::to_string(words) + " with " + std::to_string(count) + " nodes");
  const size_t expected = kHeaderBytes + size_t(count - 1) * kNodeBytes + 8;
  need(kHeaderBytes, expected - kHeaderBytes, "the nodes and checksum");
  if (size != expected)
    fail(path, expected, std::to_string(size - expected) + " trailing bytes after the checksum");
  const uint64_t sum = get_u64(&b[expected - 8]);
  if (sum != fnv1a(b, expected - 8))
    fail(path, expected - 8, "checksum mismatch: the file is corrupt");

  Vocabulary v;
  v.k_ = static_cast<int>(k);
  v.depth_ = static_cast<int>(depth);
  v.nodes_.resize(count);
  uint32_t leaves = 0;
  for (uint32_t i = 1; i < count; ++i) {
    const size_t off = kHeaderBytes + size_t(i - 1) * kNodeBytes;
    Node& n = v.nodes_[i];
    n.parent = get_u32(&b[off]);
    const uint8_t leaf = b[off + 4];
    std::memcpy(n.desc, &b[off + 5], 32);
    n.weight = get_f32(&b[off + 37]);
    if (n.parent >= i) fail(path, off, "node " + std::to_string(i) + " has parent " +
                                           std::to_string(n.parent) + ", expected an earlier node");
    Node& p = v.nodes_[n.parent];
    if (n.parent != 0 && p.word >= 0) fail(path, off, "node " + std::to_string(i) + "'s parent is a leaf");
    if (i > 1 && n.parent < v.nodes_[i - 1].parent)
      fail(path, off, "nodes not in breadth-first order");
    if (p.children.size() >= k) fail(path, off, "more than " + std::to_string(k) + " children");
    n.level = static_cast<uint8_t>(p.level + 1);
    if (n.level > depth) fail(path, off, "node deeper than the depth " + std::to_string(depth));
    if (leaf > 1) fail(path, off + 4, "leaf flag " + std::to_string(leaf) + ", expected 0 or 1");
    if (!std::isfinite(n.weight) || n.weight < 0 || (leaf == 0 && n.weight != 0))
      fail(path, off + 37, "invalid weight " + std::to_string(n.weight));
    p.children.push_back(i);
    n.word = leaf ? 0 : -1;  // marks a leaf until index_words()
    if (leaf) ++leaves;
  }
  for (uint32_t i = 0; i < count; ++i)
    if ((v.nodes_[i].word < 0 || i == 0) && v.nodes_[i].children.empty())
      fail(path, i == 0 ? 20 : kHeaderBytes + size_t(i - 1) * kNodeBytes,
           "inner node " + std::to_string(i) + " has no children");
  if (leaves != words)
    fail(path, 24, "word count " + std::to_string(words) + " but " + std::to_string(leaves) + " leaves");
  v.index_words();
  return v;
}

// dladdr needs an address inside this library.
static void vocabulary_anchor() {}

std::string find_vocabulary(const std::string& override_path) {
  namespace fs = std::filesystem;
  if (!override_path.empty()) {
    // load() says what else is wrong with it (a device, a FIFO, too large).
    std::error_code ec;
    if (fs::exists(override_path, ec)) return override_path;
    throw DataError(override_path + ": ORB vocabulary not found");
  }
  std::vector<std::string> tried;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&vocabulary_anchor), &info) && info.dli_fname) {
    std::error_code ec;
    fs::path lib = fs::canonical(fs::path(info.dli_fname), ec);
    if (ec) lib = fs::path(info.dli_fname);
    tried.push_back((lib.parent_path() / "vision_orb" / "orb_vocabulary.bin").string());
  }
#ifdef WISP_VISION_ORB_SOURCE_DIR
  tried.push_back(std::string(WISP_VISION_ORB_SOURCE_DIR) + "/vocabulary/orb_vocabulary.bin");
#endif
  for (const std::string& p : tried)
    if (fs::is_regular_file(p)) return p;
  std::ostringstream msg;
  msg << "ORB vocabulary orb_vocabulary.bin not found; tried:";
  for (const std::string& p : tried) msg << " " << p;
  throw DataError(msg.str());
}

Vocabulary load_default_vocabulary(const std::string& override_path) {
  return Vocabulary::load(find_vocabulary(override_path));
}

}  // namespace wisp::vision
