// Malformed pipelines: each problem is reported at its line:column with a clear message, and
// every problem of a file is reported at once.
#include "graph/pipeline.h"
#include "tests/graph/test_nodes.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace soma::test {
namespace {

using graph::PipelineError;

class PipelineErrors : public ::testing::Test {
protected:
    PipelineErrors() { registerTestNodes(registries, log); }

    std::vector<std::string> errorsOf(const std::string& yaml, const std::vector<graph::Override>& overrides = {}) {
        try {
            graph::parsePipeline(yaml, "p.yaml", ".", registries.nodes, overrides);
        } catch (const PipelineError& e) {
            std::vector<std::string> lines;
            for (const auto& d : e.diagnostics()) lines.push_back(d.str());
            return lines;
        }
        return {};
    }

    // Exactly one error, at `where`, containing `message`.
    void expectError(const std::string& yaml, const std::string& where, const std::string& message) {
        std::vector<std::string> errors = errorsOf(yaml);
        ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
        EXPECT_EQ(errors[0].rfind(where + ": error: ", 0), 0u) << errors[0];
        EXPECT_NE(errors[0].find(message), std::string::npos) << errors[0];
    }

    graph::Registries registries;
    ComputeLog log;
};

TEST_F(PipelineErrors, InvalidYamlReportsTheParserPosition) {
    expectError("pipeline: p\nnodes: {a: {type: test.const}\noutputs: [a.out]\n", "p.yaml:3:1", "invalid YAML");
}

TEST_F(PipelineErrors, AMissingOutputsOrNodesListIsNamed) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const}\n", "p.yaml:1:1", "'outputs' must be a non-empty list");
    std::vector<std::string> errors = errorsOf("pipeline: p\n");
    ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
    EXPECT_NE(errors[0].find("'nodes' must be a non-empty map"), std::string::npos) << errors[0];
    EXPECT_NE(errors[1].find("'outputs' must be a non-empty list"), std::string::npos) << errors[1];
}

TEST_F(PipelineErrors, UnknownNodeTypeSuggestsTheNearest) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.cnst}\noutputs: [a.out]\n", "p.yaml:3:13",
                "unknown node type 'test.cnst' (did you mean 'test.const'?)");
}

TEST_F(PipelineErrors, UnknownParameterSuggestsTheNearest) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const, params: {valeu: 2}}\noutputs: [a.out]\n", "p.yaml:3:34",
                "unknown parameter 'valeu' for test.const (did you mean 'value'?)");
}

TEST_F(PipelineErrors, MistypedParameterNamesTheExpectedType) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const, params: {value: tall}}\noutputs: [a.out]\n",
                "p.yaml:3:41", "parameter 'value' of a (test.const) expects a finite number (m), got 'tall'");
}

TEST_F(PipelineErrors, IntegerParameterRejectsFractions) {
    expectError("pipeline: p\nnodes:\n  a:\n    type: test.options\n    params:\n      count: 2.5\noutputs: [a.out]\n",
                "p.yaml:6:14", "expects an integer, got '2.5'");
}

TEST_F(PipelineErrors, OutOfRangeValueShowsTheRangeAndUnit) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const, params: {value: 5000}}\noutputs: [a.out]\n",
                "p.yaml:3:41", "parameter 'value' of a (test.const) = 5000 is out of range [-1000, 1000] (m)");
}

TEST_F(PipelineErrors, OutOfRangeListElementIsReported) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.options, params: {radii: {from: 0.5, to: 1.5, step: 0.5}}}\n"
                "outputs: [a.out]\n",
                "p.yaml:3:43", "= 1.5 is out of range [0, 1] (m)");
}

TEST_F(PipelineErrors, EnumValueSuggestsTheNearestChoice) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.options, params: {mode: exakt}}\noutputs: [a.out]\n",
                "p.yaml:3:42", "expects one of fast|exact, got 'exakt' (did you mean 'exact'?)");
}

TEST_F(PipelineErrors, UnknownInputPortListsTheNodesInputs) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const}\n  b: {type: test.add, in: {a: a.out, c: a.out}}\n"
                "outputs: [b.sum]\n",
                "p.yaml:4:38", "unknown input port 'c' on test.add; its inputs: a, b");
}

TEST_F(PipelineErrors, UnknownOutputPortOfUpstreamNode) {
    expectError(
        "pipeline: p\nnodes:\n  a: {type: test.const}\n  b: {type: test.add, in: {a: a.sum}}\noutputs: [b.sum]\n",
        "p.yaml:4:31", "node 'a' (test.const) has no output 'sum'; its outputs: out");
}

TEST_F(PipelineErrors, UnknownUpstreamNodeSuggestsTheNearest) {
    expectError("pipeline: p\nnodes:\n  alpha: {type: test.const}\n  b: {type: test.add, in: {a: alpah.out}}\n"
                "outputs: [b.sum]\n",
                "p.yaml:4:31", "no node 'alpah' (did you mean 'alpha'?)");
}

TEST_F(PipelineErrors, PortTypeMismatchNamesBothTypes) {
    registries.values.add({"Text", "text", [](auto&, auto&, auto&) { return std::vector<std::string>{}; },
                           [](auto&, auto&) { return graph::ValuePtr(); }});
    registries.nodes.add("test.text", [](graph::NodeBuilder& b) {
        b.doc("text").compute([](graph::ComputeContext&) {});
        b.output("out", "Text").doc("text");
    });
    expectError(
        "pipeline: p\nnodes:\n  t: {type: test.text}\n  b: {type: test.add, in: {a: t.out}}\noutputs: [b.sum]\n",
        "p.yaml:4:31", "input 'a' of node 'b' (test.add) expects Number but t.out is Text");
}

TEST_F(PipelineErrors, MissingInputIsReportedAtTheNode) {
    expectError("pipeline: p\nnodes:\n  b: {type: test.add}\noutputs: [b.sum]\n", "p.yaml:3:3",
                "node 'b' (test.add) is missing input 'a' (Number)");
}

TEST_F(PipelineErrors, MissingRequiredParameterIsReportedAtTheNode) {
    expectError("pipeline: p\nnodes:\n  f: {type: test.needs_file}\noutputs: [f.out]\n", "p.yaml:3:3",
                "node 'f' (test.needs_file) needs parameter 'path' (path)");
}

TEST_F(PipelineErrors, DuplicateNodeId) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.const}\n  a: {type: test.const}\noutputs: [a.out]\n",
                "p.yaml:4:3", "duplicate node id 'a'");
}

TEST_F(PipelineErrors, CyclePrintsTheWholeCycle) {
    expectError("pipeline: p\nnodes:\n  a: {type: test.add, in: {a: c.sum}}\n  b: {type: test.add, in: {a: a.sum}}\n"
                "  c: {type: test.add, in: {a: b.sum}}\noutputs: [c.sum]\n",
                "p.yaml:4:31", "cycle: b -> c -> a -> b");
}

TEST_F(PipelineErrors, UnknownPipelineParameterInSubstitution) {
    expectError("pipeline: p\nparams: {voxel: 0.01}\nnodes:\n  a: {type: test.const, params: {value: '${voxl}'}}\n"
                "outputs: [a.out]\n",
                "p.yaml:4:41", "unknown pipeline parameter '${voxl}' (did you mean 'voxel'?)");
}

TEST_F(PipelineErrors, UnknownOutputAndUnknownTopLevelKey) {
    std::vector<std::string> errors = errorsOf(
        "pipeline: p\nnode:\n  a: {type: test.const}\nnodes:\n  a: {type: test.const}\noutputs: [a.out, z.out]\n");
    ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
    EXPECT_EQ(errors[0], "p.yaml:2:1: error: unknown top-level key 'node' (did you mean 'nodes'?); expected pipeline, "
                         "params, nodes, outputs");
    EXPECT_EQ(errors[1], "p.yaml:6:18: error: no node 'z'");
}

TEST_F(PipelineErrors, AllProblemsAreReportedAtOnce) {
    std::vector<std::string> errors = errorsOf("pipeline: p\nnodes:\n  a: {type: test.cnst}\n"
                                               "  b: {type: test.const, params: {value: x}}\n"
                                               "  c: {type: test.add}\noutputs: [b.out]\n");
    ASSERT_EQ(errors.size(), 3u) << ::testing::PrintToString(errors);
    EXPECT_NE(errors[0].find("p.yaml:3:"), std::string::npos);
    EXPECT_NE(errors[1].find("p.yaml:4:"), std::string::npos);
    EXPECT_NE(errors[2].find("p.yaml:5:"), std::string::npos);
}

TEST_F(PipelineErrors, BadOverrideIsReportedAsTheCommandLine) {
    std::vector<std::string> errors =
        errorsOf("pipeline: p\nparams: {voxel: 0.01}\nnodes:\n  a: {type: test.const, params: {value: '${voxel}'}}\n"
                 "outputs: [a.out]\n",
                 {{"a.value", "9999"}, {"voxle", "1"}, {"zz.value", "1"}});
    ASSERT_EQ(errors.size(), 3u) << ::testing::PrintToString(errors);
    EXPECT_NE(errors[0].find(
                  "command line: --set voxle=1: error: the pipeline has no parameter 'voxle' (did you mean 'voxel'?)"),
              std::string::npos)
        << errors[0];
    EXPECT_NE(errors[1].find("command line: --set zz.value=1: error: no node 'zz'"), std::string::npos) << errors[1];
    EXPECT_NE(
        errors[2].find(
            "command line: --set a.value=9999: error: parameter 'value' of a (test.const) = 9999 is out of range"),
        std::string::npos)
        << errors[2];
}

TEST_F(PipelineErrors, ValidPipelineResolvesSubstitutionsOverridesAndRanges) {
    graph::Pipeline p = graph::parsePipeline("pipeline: p\nparams: {r: 0.2, label: x}\nnodes:\n"
                                             "  o: {type: test.options, params: {radii: {from: 0.03, to: 0.30, step: "
                                             "0.01}, label: 'pre_${label}', count: 4}}\n"
                                             "  a: {type: test.const, params: {value: '${r}'}}\n"
                                             "  s: {type: test.scale, in: {in: a.out}}\noutputs: [o.out, s]\n",
                                             "p.yaml", ".", registries.nodes,
                                             {{"r", "0.5"}, {"s.type", "test.mul"}, {"o.flag", "true"}});
    EXPECT_EQ(p.find("o")->params.numbers("radii").size(), 28u); // the thesis's 0.03..0.30 by 0.01
    EXPECT_NEAR(p.find("o")->params.numbers("radii").back(), 0.30, 1e-12);
    EXPECT_EQ(p.find("o")->params.text("label"), "pre_x");
    EXPECT_TRUE(p.find("o")->params.boolean("flag"));
    EXPECT_EQ(p.find("a")->params.number("value"), 0.5);
    EXPECT_EQ(p.find("s")->type->name, "test.mul");
    ASSERT_EQ(p.outputs.size(), 2u);
    EXPECT_EQ(p.outputs[1].str(), "s.out"); // a bare node id means all its outputs
    // Topological order: a before s.
    auto index = [&](const std::string& id) {
        for (std::size_t i = 0; i < p.nodes.size(); ++i)
            if (p.nodes[i].id == id) return i;
        return p.nodes.size();
    };
    EXPECT_LT(index("a"), index("s"));
}

// A path written in the pipeline file resolves against the file's folder (when the node reads
// it); one typed with --set, on the node or through a pipeline parameter, means the working
// directory's, as a shell user expects.
TEST_F(PipelineErrors, PathsFromTheCommandLineAreRelativeToTheWorkingDirectory) {
    const std::string yaml = "pipeline: p\nparams: {scan: in.txt}\nnodes:\n"
                             "  a: {type: test.needs_file, params: {path: '${scan}'}}\n"
                             "  b: {type: test.needs_file, params: {path: other.txt}}\noutputs: [a.out, b.out]\n";
    const std::string here = std::filesystem::current_path().lexically_normal().string();
    graph::Pipeline inFile = graph::parsePipeline(yaml, "p.yaml", "/pipelines", registries.nodes);
    EXPECT_EQ(inFile.find("a")->params.text("path"), "in.txt");
    graph::Pipeline set = graph::parsePipeline(yaml, "p.yaml", "/pipelines", registries.nodes,
                                               {{"scan", "scans/s1.txt"}, {"b.path", "b.txt"}});
    EXPECT_EQ(set.find("a")->params.text("path"), (std::filesystem::path(here) / "scans/s1.txt").string());
    EXPECT_EQ(set.find("b")->params.text("path"), (std::filesystem::path(here) / "b.txt").string());
    graph::Pipeline absolute =
        graph::parsePipeline(yaml, "p.yaml", "/pipelines", registries.nodes, {{"scan", "/data/s1.txt"}});
    EXPECT_EQ(absolute.find("a")->params.text("path"), "/data/s1.txt");
}

} // namespace
} // namespace soma::test
