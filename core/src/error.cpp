// The destructors of the error types are defined here, out of line, so that their vtables and
// type information live in libwisp_core: an error thrown by a plugin then stays valid after
// the plugin's library is unloaded during stack unwinding (a run's plugins are gone before
// main() catches the error).
#include "wisp/error.hpp"

namespace wisp {

Error::~Error() = default;
ConfigError::~ConfigError() = default;
DataError::~DataError() = default;
PluginError::~PluginError() = default;

}  // namespace wisp
