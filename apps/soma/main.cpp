#include "graph/cli.h"
#include "nodes/register.h"

int main(int argc, char** argv) {
    soma::graph::Registries registries;
    soma::nodes::registerAll(registries);
    return soma::graph::runCli(argc, argv, registries);
}
