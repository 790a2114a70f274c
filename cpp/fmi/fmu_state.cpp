#include "fmu_state.hpp"

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hydrolink::fmi::fmu_state {

namespace {
using State = std::vector<double>;
const State& as_state(const void* state) { return *static_cast<const State*>(state); }
}  // namespace

Status get(const Instance& in, void** state) {
  if (!state) return Status::kError;
  if (*state) *static_cast<State*>(*state) = in.pack();  // overwrite the importer's earlier state
  else *state = new State(in.pack());
  return Status::kOk;
}

Status set(Instance& in, const void* state) { return state ? in.unpack(as_state(state)) : Status::kError; }

void release(void** state) {
  if (!state) return;
  delete static_cast<State*>(*state);
  *state = nullptr;
}

Status serialized_size(const void* state, std::size_t* size) {
  if (!state || !size) return Status::kError;
  *size = as_state(state).size() * sizeof(double);
  return Status::kOk;
}

Status serialize(const void* state, void* bytes, std::size_t size, const char* function) {
  if (!state || !bytes) throw std::invalid_argument(std::string(function) + ": a null state or buffer");
  const State& s = as_state(state);
  if (size != s.size() * sizeof(double))
    throw std::invalid_argument(std::string(function) + ": size " + std::to_string(size) + ", expected the state's " +
                                std::to_string(s.size() * sizeof(double)) + " bytes (SerializedFMUStateSize)");
  std::memcpy(bytes, s.data(), size);
  return Status::kOk;
}

Status deserialize(const void* bytes, std::size_t size, void** state, const char* function) {
  if (!bytes || !state) throw std::invalid_argument(std::string(function) + ": a null buffer or state");
  if (size % sizeof(double) != 0)
    throw std::invalid_argument(std::string(function) + ": size " + std::to_string(size) +
                                ", expected a multiple of 8 bytes");
  auto s = std::make_unique<State>(size / sizeof(double));
  std::memcpy(s->data(), bytes, size);
  *state = s.release();  // a new state (the standard: the importer frees it)
  return Status::kOk;
}

}  // namespace hydrolink::fmi::fmu_state
