#pragma once
// Include first, before any wisp header. A DataError thrown here is caught by the `wisp`
// command after the runtime has unloaded this library; with the plugin's default hidden
// visibility its vtable would be this library's copy and what() would crash. Exported, the
// dynamic linker binds it to libwisp_core's copy, which outlives us.
#pragma GCC visibility push(default)
#include "wisp/error.hpp"
#pragma GCC visibility pop
