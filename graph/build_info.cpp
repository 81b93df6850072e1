#include "graph/build_info.h"

#include "build_commit.h" // generated at every build (cmake/build_commit.cmake)

#include <CLI/Version.hpp>
#include <nlohmann/json.hpp>
#include <oneapi/tbb/version.h>
#include <xxhash.h>

namespace soma::graph {

BuildInfo engineBuildInfo() {
    BuildInfo info{SOMA_VERSION, SOMA_COMMIT, SOMA_BUILD, SOMA_COMPILER, {}};
    info.libraries = {
        {"oneTBB", TBB_VERSION_STRING},
        {"yaml-cpp", SOMA_YAML_CPP},
        {"CLI11", CLI11_VERSION},
        {"nlohmann-json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
        {"xxHash", std::to_string(XXH_VERSION_MAJOR) + "." + std::to_string(XXH_VERSION_MINOR) + "." +
                       std::to_string(XXH_VERSION_RELEASE)},
    };
    return info;
}

std::string versionText(const BuildInfo& info) {
    std::string text = "soma " + info.version + "\ncommit " + info.commit + "\nbuild " + info.buildType + ", " +
                       info.compiler + "\nlibraries:";
    for (const auto& [name, version] : info.libraries) text += " " + name + " " + version + ",";
    text.back() = '\n';
    return text;
}

} // namespace soma::graph
