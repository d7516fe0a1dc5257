#pragma once
// The built-in controller types (runner/controllers/*_entry.cc): their
// registrations carry builders, which belong to the runner, so the scenario
// layer's registry (scenario/controller_registry.h) is filled from here.

namespace nmpc {

/// Hands the built-in controllers to the registry, in documentation order.
/// Every program that reads, validates, documents or runs scenarios calls it
/// once before (the registry refuses to answer until then); later calls do
/// nothing. Thread-safe.
void RegisterBuiltInControllers();

}  // namespace nmpc
