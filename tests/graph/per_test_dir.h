#pragma once
// A scratch folder for each test, for the suites that write caches and results (graph, nodes,
// apt, cass): named by the process and the running test, so parallel runs never share one.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace soma::test {

/// temp/<prefix><pid>-<test name>; neither created nor removed here.
inline std::filesystem::path perTestDir(const std::string& prefix) {
    return std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "-" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

/// A fixture whose every test has a scratch folder, `dir` (perTestDir(prefix)): what an earlier,
/// killed run left there is removed when the fixture is made, and the folder when it is destroyed.
/// Not created here.
class ScratchDirTest : public ::testing::Test {
protected:
    explicit ScratchDirTest(const std::string& prefix) : dir(perTestDir(prefix)) { std::filesystem::remove_all(dir); }
    ~ScratchDirTest() override { std::filesystem::remove_all(dir); }

    const std::filesystem::path dir;
};

} // namespace soma::test
