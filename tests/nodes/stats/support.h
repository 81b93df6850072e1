#pragma once
// Shared test support: deterministic study data, temp files, and running the reference tools
// (SciPy, R/psych) as child processes whose "key value" output we parse.

#include "nodes/stats/descriptive.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace soma::stats::test {

std::string sharedDataDir();
std::string testSourceDir();

/// A fresh directory under the system temp dir, removed at exit of the process.
std::string tempDir();
/// Write columns (equal length) as CSV with a header; NaN is written as NA.
std::string writeCsv(const std::string& name, const std::vector<std::string>& header,
                     const std::vector<Sample>& columns);

/// The interpreter that can import scipy ("/usr/bin/python3" first: a pyenv shim on PATH may
/// lack it), or nullopt.
std::optional<std::string> pythonWithScipy();
/// Rscript if it can load psych (and nortest when `nortest`), or nullopt.
std::optional<std::string> rscriptWithPsych(bool nortest = false);

using Reference = std::map<std::string, double>;
/// Runs `command`, parses lines "key value"; throws std::runtime_error on failure.
Reference runReference(const std::string& command);
Reference scipy(const std::string& python, const std::string& args);
Reference rPsych(const std::string& rscript, const std::string& args);
double at(const Reference& ref, const std::string& key);

/// Relative difference |a - b| / |b| (absolute when b == 0), recorded per category so the
/// run ends with the worst agreement seen ("estimate vs SciPy", "p vs R", ...).
double relativeDifference(double ours, double reference);
void record(const std::string& category, double relDiff);
void printAgreementSummary();

/// 30 subjects' waist girths (cm): true girth N(82, 11), k raters with fixed offsets,
/// measurement noise 0.7 cm, rounded to the tape's 0.1 cm. Deterministic (own Box-Muller
/// on std::mt19937, whose sequence the standard fixes).
Eigen::MatrixXd waistGirths(int subjects, int raters, unsigned seed);
/// Scan-derived waist vs tape waist for the same subjects: (scan, tape).
std::pair<Sample, Sample> scanVsTape(int subjects, unsigned seed);
Sample normalSample(int n, double mean, double sd, unsigned seed);

} // namespace soma::stats::test

// Expect `ours` within `rel` relative of `ref`, and record the difference under `category`.
#define EXPECT_AGREES(ours, ref, rel, category, label)                                                                 \
    do {                                                                                                               \
        const double soma_o_ = (ours), soma_r_ = (ref);                                                                \
        const double soma_d_ = ::soma::stats::test::relativeDifference(soma_o_, soma_r_);                              \
        ::soma::stats::test::record(category, soma_d_);                                                                \
        EXPECT_LE(soma_d_, rel) << (label) << ": ours " << soma_o_ << " reference " << soma_r_;                        \
    } while (0)
