#pragma once
/// \file build_info.h
/// \brief What `soma --version` reports: the source commit and how this binary was built.

#include <string>
#include <utility>
#include <vector>

namespace soma::graph {

struct BuildInfo {
    std::string version;   ///< the project's version (CMakeLists.txt)
    std::string commit;    ///< `git describe --always --dirty` of the tree at build time
    std::string buildType; ///< CMAKE_BUILD_TYPE, and the sanitizers if any
    std::string compiler;
    /// Library name and version, as compiled against; the node families add theirs.
    std::vector<std::pair<std::string, std::string>> libraries;
};

/// The engine's part: version, commit, build, compiler, and the libraries the engine uses.
BuildInfo engineBuildInfo();

/// The multi-line text of `soma --version`.
std::string versionText(const BuildInfo& info);

} // namespace soma::graph
