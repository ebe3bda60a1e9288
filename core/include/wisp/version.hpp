#pragma once
// Versions of the wisp runtime and of its plugin ABI.

/// Bumped whenever a public type a plugin sees changes layout or meaning. The loader refuses a
/// plugin built against another value, because such a plugin would read our structs wrongly.
#define WISP_API_VERSION 8  // 3: Source::live(), Sensor::after_update(); 4: ImuSample;
                            // 5: Sensor::mapped_landmarks(), status(),
                            //    ModelMeasurement (plugin-defined residuals);
                            // 6: Codec::encode_into(), decode_into() (reusable buffers),
                            //    a live Source may yield a late sample;
                            // 7: Config::log() (the instance's Logger);
                            // 8: PluginPayload (plugin-defined samples)

/// Version of the wisp runtime itself (semantic versioning), printed by `wisp --version`.
#define WISP_VERSION_STRING "0.1.0"
