#pragma once
// `wisp codec`: encode, decode and benchmark images with codec plugins from the command line.
// Codecs come through the loader (core links no image library): a PNG file is read and
// written with codec_png.
//
//   wisp codec encode --codec NAME [--set k=v]... [raw options] IN OUT
//   wisp codec decode --codec NAME [--set k=v]... IN OUT
//   wisp codec bench DIR [--json] [--codec NAME[:k=v,...]]... [--frames N] [--this-allocator]
//   (raw options: --width W --height H --format depth16|gray8|rgb8|bgr8 --depth-unit M;
//    every subcommand also takes --plugin-path DIR)
//
// NAME is a plugin (codec_rvl) or its short form (rvl, png, zstd; jpeg = codec_png with
// format: jpeg). IN/OUT ending in .png are PNG files, anything else raw pixels or a stream.
#include <ostream>
#include <string>
#include <vector>

namespace wisp {

/// Runs `wisp codec` with `args` (the words after "wisp codec"). Results go to `out`, messages
/// (prefixed "wisp codec: ") to `err`. Returns 0, kExitUsage (bad command line or codec
/// config), kExitInputData (missing, corrupt or truncated input, with the byte offset) or
/// kExitPluginLoad (codec plugin missing). `self` is the wisp program, which `codec bench`
/// runs again with glibc keeping freed memory to compare; empty (in-process callers): that
/// setting is not measured.
int codec_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                  const std::string& self = "");

}  // namespace wisp
