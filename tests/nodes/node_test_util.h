#pragma once
// A fixture for the suites that compute nodes one at a time, without a pipeline (apt, cass):
// the value types registered, a scratch folder per test, and one node computed from its
// default parameters.
#include "graph/registry.h"
#include "nodes/register.h"
#include "tests/graph/per_test_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace soma::test {

class NodeTest : public ::testing::Test {
protected:
    using Register = void (*)(graph::Registries&);
    /// `prefix` names the scratch folder (perTestDir); `nodeSets` register the node types used.
    NodeTest(std::string prefix, std::initializer_list<Register> nodeSets)
        : prefix_(std::move(prefix)), nodeSets_(nodeSets) {}

    void SetUp() override {
        nodes::registerValueTypes(registries);
        for (Register add : nodeSets_) add(registries);
        dir = perTestDir(prefix_);
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }

    /// Computes `node` in `dir` with its default parameters, `set` over them; returns its outputs.
    std::map<std::string, graph::ValuePtr> compute(const graph::NodeType& node,
                                                   std::map<std::string, graph::ValuePtr> inputs,
                                                   const std::map<std::string, graph::ParamValue>& set,
                                                   std::function<void(double, const std::string&)> progress,
                                                   std::function<void(const std::string&)> warn) {
        graph::Params params;
        for (const graph::ParamDecl& p : node.params)
            if (p.defaultValue) params.set(p.name, *p.defaultValue);
        for (const auto& [name, value] : set) params.set(name, value);
        graph::ComputeContext ctx(node, "n1", "0123456789abcdef", params, std::move(inputs), dir, std::move(progress),
                                  std::move(warn), nullptr);
        node.compute(ctx);
        return ctx.outputs();
    }

    graph::Registries registries;
    std::filesystem::path dir;

private:
    std::string prefix_;
    std::vector<Register> nodeSets_;
};

} // namespace soma::test
