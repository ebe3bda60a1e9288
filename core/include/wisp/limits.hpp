#pragma once
// Resource limits on everything wisp reads, in one place (README, "Resource limits"). Input
// comes from users and datasets; a limit turns a hostile or broken file into an error that
// names it instead of exhausting memory or hanging on a device that never ends.
#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>

namespace wisp {

/// Largest file wisp reads whole into memory (configs, included configs, floor plans and
/// floor_info.json, results files).
constexpr uint64_t kMaxInputFileBytes = 16ull << 20;
/// Largest image or encoded frame read (`wisp codec`, RGB-D frames, textures; an 8K RGB frame
/// fits).
constexpr uint64_t kMaxImageFileBytes = 256ull << 20;
/// Most pixels a decoded image may have (8192 x 8192): a compressed file of a few bytes can
/// declare an image of billions. Handed to OpenCV's decoders as OPENCV_IO_MAX_IMAGE_PIXELS.
constexpr uint64_t kMaxImagePixels = 1ull << 26;
/// Largest trained model a plugin reads whole: vision_orb's ORB vocabulary (10^6 words, k = 10
/// and depth 6, is 1.1 million nodes of 41 bytes: 46 MB).
constexpr uint64_t kMaxModelFileBytes = 64ull << 20;
/// Longest line of a text data file (TextReader, trajectory files).
constexpr size_t kMaxLineBytes = 1u << 20;
/// Most nodes a config may hold once YAML aliases are expanded (`*a` copies what `&a` names).
constexpr size_t kMaxConfigNodes = 1000000;
/// Deepest nesting of lists and maps in a config.
constexpr size_t kMaxConfigDepth = 64;
/// Longest value a config string may grow to once its `${key}` references are expanded (each
/// may refer to others, so a few short lines could otherwise spell gigabytes).
constexpr size_t kMaxExpandedValueBytes = 64u << 10;
/// Longest chain of config files including one another.
constexpr size_t kMaxIncludeDepth = 16;

/// "" when `path` is a regular file of at most `max_bytes`, else what is wrong with it, e.g.
/// "expected a regular file, found a character device". Devices, FIFOs and directories are
/// refused: /dev/zero never ends and a FIFO may block forever.
std::string input_file_problem(const std::string& path, uint64_t max_bytes = kMaxInputFileBytes);

/// Reads the whole of `path` into `text` after input_file_problem() found nothing wrong;
/// returns the problem ("" on success), or the reason the file could not be opened.
std::string read_input_file(const std::string& path, std::string* text,
                            uint64_t max_bytes = kMaxInputFileBytes);

/// Result of read_line().
enum class LineRead { kLine, kEnd, kTooLong };

/// The next line of `in` without its "\n" or "\r\n", reading at most `max_bytes` of it:
/// kTooLong when the line goes on past that (nothing more of it is read), kEnd at the end.
LineRead read_line(std::istream& in, std::string& line, size_t max_bytes = kMaxLineBytes);

/// "16 MiB", "1 MiB", "512 bytes": a limit as the messages print it.
std::string byte_size_text(uint64_t bytes);

}  // namespace wisp
