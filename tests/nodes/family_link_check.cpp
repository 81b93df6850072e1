// One node family's registration, linked with that family's library alone (tests/nodes/CMakeLists.txt):
// it links only if the family's CMakeLists.txt names every family and library its nodes use. Run, it
// checks that the family registered something, and node types under its own prefix only (the
// prefix of a node type names its folder).
#include "nodes/register.h"

#include "graph/registry.h"

#include <iostream>
#include <string>

int main() {
    soma::graph::Registries registries;
    SOMA_FAMILY_REGISTER(registries);
    const std::string prefix = SOMA_FAMILY_PREFIX;
    std::size_t own = 0, other = 0;
    for (const soma::graph::NodeType* type : registries.nodes.all())
        (type->name.rfind(prefix, 0) == 0 ? own : other) += 1;
    std::cout << own << " node types named " << prefix << "*, " << other << " others, " << registries.commands.size()
              << " commands\n";
    return own + registries.commands.size() > 0 && other == 0 ? 0 : 1;
}
