#include "dodge/agent/transport.hpp"

namespace dodge::agent {

// Out of line so that the vtable has one home.
Transport::~Transport() = default;

}  // namespace dodge::agent
