// Hands a ready transport to a socketcan bus that a test (or an embedding
// program) configures: provide it under a name, then configure the bus with
// `transport: injected, interface: <name>`. The bus takes it over once.
#pragma once

#include <memory>
#include <string>

#include "sortcell/canopen/transport.hpp"

namespace sortcell::canopen {

void provide_transport(const std::string& name, std::unique_ptr<CanTransport> transport);
Result<std::unique_ptr<CanTransport>> take_transport(const std::string& name);

}  // namespace sortcell::canopen
