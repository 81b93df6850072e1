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

} // namespace soma::test
