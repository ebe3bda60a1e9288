#pragma once
// JSON text of a document whose strings came from outside (file names, SSIDs, plugin names):
// bytes that are not UTF-8 become U+FFFD instead of an exception halfway through a write.
#include <nlohmann/json.hpp>
#include <string>

namespace wisp {

inline std::string json_text(const nlohmann::json& doc, int indent = 2) {
  return doc.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace wisp
