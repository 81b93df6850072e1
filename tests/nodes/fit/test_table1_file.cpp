// pipelines/table1_file.yaml end to end: a virtual scan written as a file (soma scan), measured with
// no landmark file; the landmarks it used against the scan's true landmarks (soma scan writes them).
#include "nodes/values/landmarks_value.h"
#include "tests/graph/run_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace {

std::map<std::string, std::array<double, 3>> readLandmarks(const fs::path& csv) {
    std::map<std::string, std::array<double, 3>> out;
    for (const soma::nodes::NamedPoint& p : soma::nodes::readLandmarksCsv(csv)) out[p.name] = p.position;
    return out;
}

// Measured (male-average, arms relaxed, 300 rows): every Table 1 value given, landmark median error
// 1.5 mm, none missing.
TEST(Table1File, AScanFileWithNoLandmarkFileGetsEveryTable1ValueFromTheFittedTemplate) {
    const fs::path dir = fs::temp_directory_path() / "soma_table1_file";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string soma = "'" SOMA_BINARY "'";
    soma::test::CommandOutcome scan = soma::test::runCommand(
        soma + " scan --preset male-average --pose arms-relaxed --resolution 300 --out '" + (dir / "s").string() + "'");
    ASSERT_EQ(scan.status, 0) << scan.output;
    soma::test::CommandOutcome run = soma::test::runCommand(
        soma + " run '" SOMA_PIPELINES "/table1_file.yaml' --quiet --set scan='" + (dir / "s" / "scan.ply").string() +
        "' --cache '" + (dir / "cache").string() + "' --results '" + (dir / "results").string() + "'");
    ASSERT_EQ(run.status, 0) << run.output;
    const fs::path out = dir / "results" / "table1_file";
    std::ifstream details(out / "measured.details.csv");
    std::string line;
    std::getline(details, line);
    int rows = 0;
    while (std::getline(details, line)) {
        ++rows;
        EXPECT_NE(line.find("\"measured\""), std::string::npos) << line;
    }
    EXPECT_EQ(rows, 28);
    // The scan file is in millimetres or metres as soma scan writes it; acquire.file reads it into
    // the same frame as the truth (metres, z up, floor 0).
    const auto truth = readLandmarks(dir / "s" / "landmarks.csv"), used = readLandmarks(out / "named.landmarks.csv");
    std::vector<double> errors;
    for (const auto& [name, t] : truth) {
        auto u = used.find(name);
        ASSERT_NE(u, used.end()) << name << " missing";
        errors.push_back(std::hypot(u->second[0] - t[0], u->second[1] - t[1], u->second[2] - t[2]) * 1e3);
    }
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[errors.size() / 2], 5);
}

} // namespace
