// Entry points of the libtorch plugin (libdropd_torchscript.so). libtorch takes about a second to
// load and initialise, so it is not linked into dropd_perception: MakeInferenceBackend() dlopen()s
// this module the first time a TorchScript model is requested, and programs that never run one
// (most tests, `dropd --help`) never load libtorch.

#include "dropd/perception/torchscript_backend.h"

extern "C" {

// Creates an unloaded TorchScriptBackend; throws ConfigError for invalid options.
dropd::perception::InferenceBackend* DropdCreateTorchScriptBackend(
    const dropd::perception::BackendOptions& options) {
  return new dropd::perception::TorchScriptBackend(options);
}

}  // extern "C"
