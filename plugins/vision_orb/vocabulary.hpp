#pragma once
// A bag of binary words for ORB descriptors (the idea of Gálvez-López & Tardós, DBoW2): a
// vocabulary tree of `branching`^`depth` leaves built by hierarchical k-majority clustering
// (k-medians in Hamming space: a cluster's centre is the bitwise majority of its members,
// seeded k-means++), each leaf a word with an inverse-document-frequency weight. An image
// becomes a sparse, L1-normalised TF-IDF vector of words; two images are compared by the L1
// score 1 − ½‖a − b‖₁ (1: the same words in the same proportions, 0: no word in common).
//
// The vocabulary is trained offline (tools/train_vocabulary.cpp) and shipped as a small
// versioned binary file (see save()).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace wisp::vision {

using WordId = uint32_t;
using NodeId = uint32_t;

/// Sparse word -> weight, sorted by word id, weights L1-normalised (sum 1) when not empty.
using BowVector = std::vector<std::pair<WordId, double>>;
/// Tree node (at a fixed level above the leaves) -> indices of the descriptors under it,
/// sorted by node id. Two images' features need only be compared within a shared node.
using FeatureVector = std::vector<std::pair<NodeId, std::vector<int>>>;

struct VocabularyOptions {
  int branching = 10;       ///< children per node (k of the k-medians), 2..64
  int depth = 3;            ///< levels below the root; branching^depth leaves at most, 1..6
  int max_iterations = 15;  ///< k-medians iterations per node (stops early when stable)
};

class Vocabulary {
 public:
  Vocabulary() = default;

  /// Builds the tree from the descriptors of every training image (N x 32 CV_8U each, one
  /// matrix an image: the images are the documents of the IDF weights). Deterministic for a
  /// given seed.
  static Vocabulary train(const std::vector<cv::Mat>& images, const VocabularyOptions& o,
                          uint64_t seed);

  /// TF-IDF bag of words of `descriptors` (N x 32 CV_8U). With `fv`, also the feature vector
  /// at `fv_levels_up` levels above the leaves (0: the words themselves).
  void transform(const cv::Mat& descriptors, BowVector& bow, FeatureVector* fv = nullptr,
                 int fv_levels_up = 2) const;
  BowVector transform(const cv::Mat& descriptors) const;

  /// Word of one 32-byte descriptor (and the node `levels_up` above it when `node` is set).
  WordId word(const uint8_t* descriptor, NodeId* node = nullptr, int levels_up = 0) const;

  /// L1 similarity of two L1-normalised vectors: 1 − ½ Σ|a_i − b_i|, in [0, 1].
  static double score(const BowVector& a, const BowVector& b);

  /// File layout (little endian): "WISPBOW1" magic, u32 version (1), u32 branching,
  /// u32 depth, u32 node count, u32 word count, then per node after the root in breadth-first
  /// order: u32 parent, u8 is_leaf, 32 bytes descriptor, f32 idf weight (0 for inner nodes);
  /// then a u64 FNV-1a checksum of every byte before it. Throws wisp::Error on I/O failure.
  void save(const std::string& path) const;
  /// Reads a file written by save(). A missing, truncated or corrupt file throws
  /// wisp::DataError naming the file and the byte offset of the problem.
  static Vocabulary load(const std::string& path);

  bool empty() const { return words_.empty(); }
  size_t size() const { return words_.size(); }  ///< number of words
  size_t nodes() const { return nodes_.size(); }
  int branching() const { return k_; }
  int depth() const { return depth_; }
  double idf(WordId w) const { return nodes_[words_[w]].weight; }
  bool operator==(const Vocabulary& o) const;

 private:
  struct Node {
    uint32_t parent = 0;
    std::vector<uint32_t> children;
    uint8_t desc[32] = {0};
    float weight = 0;        ///< idf of a leaf
    int32_t word = -1;       ///< word id of a leaf, -1 for an inner node
    uint8_t level = 0;       ///< 0: root
  };
  void build_node(uint32_t node, const std::vector<const uint8_t*>& descs, int level,
                  const VocabularyOptions& o, uint64_t& rng);
  void index_words();

  int k_ = 0, depth_ = 0;
  std::vector<Node> nodes_;       ///< nodes_[0] is the root
  std::vector<uint32_t> words_;   ///< word id -> node
};

/// Where the shipped vocabulary is looked for, in order: `override_path` when not empty (and
/// only it), then `vision_orb/orb_vocabulary.bin` next to the library holding this code (the
/// plugin's build folder or its install folder, lib/wisp/plugins/), then the source tree's
/// copy. Returns the first that exists; throws wisp::DataError listing the places tried.
std::string find_vocabulary(const std::string& override_path = "");

/// load(find_vocabulary(override_path)).
Vocabulary load_default_vocabulary(const std::string& override_path = "");

}  // namespace wisp::vision
