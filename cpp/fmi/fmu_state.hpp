// The FMU state of both FMI versions (fmi2GetFMUstate ... fmi3DeserializeFMUState): the
// numbers of Instance::pack() in a std::vector<double> on the heap, serialised as their
// bytes. fmi2FMUstate and fmi3FMUState are both void*, so one implementation serves both
// entry-point files; they only name the function in the messages.
#pragma once

#include <cstddef>

#include "instance.hpp"

namespace hydrolink::fmi::fmu_state {

// A new state in *state, or the importer's earlier one (*state != nullptr) overwritten.
Status get(const Instance& in, void** state);
Status set(Instance& in, const void* state);
void release(void** state);  // *state freed and cleared; a null handle is no error
Status serialized_size(const void* state, std::size_t* size);
// These throw std::invalid_argument naming `function` on a null pointer or a wrong size
// (the entry points' call() logs it and returns an error status).
Status serialize(const void* state, void* bytes, std::size_t size, const char* function);
Status deserialize(const void* bytes, std::size_t size, void** state, const char* function);

}  // namespace hydrolink::fmi::fmu_state
