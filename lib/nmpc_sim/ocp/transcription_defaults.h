#pragma once
// The default transcription methods, defined by the registry
// (transcription_registry.cc) so that no other file names a method; in a
// header of their own for the scenario structs, which need no more of it.

#include <string>

namespace nmpc {

/// The method of a trajopt section that names none.
const std::string& DefaultTrajoptMethod();
/// NmpcControllerOptions' default method.
const std::string& DefaultNmpcMethod();

}  // namespace nmpc
