// The worked example of Shrout & Fleiss (1979), Table 2: 6 targets rated by 4 judges.
#include "nodes/stats/icc.h"
#include "nodes/stats/table.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace soma::stats;
namespace t = soma::stats::test;

namespace {

std::string exampleFile() { return t::sharedDataDir() + "/stats/shrout_fleiss_1979.csv"; }

} // namespace

TEST(ShroutFleiss1979, PublishedIccsToTwoDecimals) {
    if (!std::filesystem::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found at " << exampleFile();
    const WideTable table = readWideCsv(exampleFile());
    ASSERT_EQ(table.subjects.size(), 6U);
    ASSERT_EQ(table.columns.size(), 4U);
    const IccResult icc = intraclassCorrelation(table.values);
    // Shrout & Fleiss (1979), Table 4.
    const std::pair<IccForm, double> published[] = {{IccForm::Icc1_1, 0.17}, {IccForm::Icc2_1, 0.29},
                                                    {IccForm::Icc3_1, 0.71}, {IccForm::Icc1_k, 0.44},
                                                    {IccForm::Icc2_k, 0.62}, {IccForm::Icc3_k, 0.91}};
    for (const auto& [form, value] : published)
        EXPECT_NEAR(std::round(icc[form].value * 100.0) / 100.0, value, 1e-9)
            << icc[form].shroutFleissName << " = " << icc[form].value;
    // Their ANOVA, Table 2: BMS 11.24, WMS 6.26, JMS 32.49, EMS 1.02.
    EXPECT_NEAR(icc.anova.msBetweenSubjects, 11.24, 0.005);
    EXPECT_NEAR(icc.anova.msWithinSubjects, 6.26, 0.005);
    EXPECT_NEAR(icc.anova.msBetweenRaters, 32.49, 0.005);
    EXPECT_NEAR(icc.anova.msResidual, 1.02, 0.005);
}

TEST(ShroutFleiss1979, AgreesWithPsychIcc) {
    if (!std::filesystem::exists(exampleFile())) GTEST_SKIP() << "Shrout-Fleiss example not found at " << exampleFile();
    const auto rscript = t::rscriptWithPsych();
    if (!rscript) GTEST_SKIP() << "Rscript with psych not found (apt-get install r-base-core r-cran-psych)";
    const WideTable table = readWideCsv(exampleFile());
    const IccResult icc = intraclassCorrelation(table.values);
    const Sample a = table.values.col(0), b = table.values.col(1), c = table.values.col(2), d = table.values.col(3);
    const auto ref = t::rPsych(*rscript, "icc " + t::writeCsv("sf.csv", table.columns, {a, b, c, d}));
    for (const IccEstimate& e : icc.estimates) {
        const std::string k = e.psychName;
        EXPECT_AGREES(e.value, t::at(ref, k + "_icc"), 1e-6, "ICC estimate vs R psych", k);
        EXPECT_AGREES(e.f, t::at(ref, k + "_F"), 1e-6, "ICC estimate vs R psych", k + " F");
        EXPECT_AGREES(e.p, t::at(ref, k + "_p"), 1e-4, "ICC p vs R psych", k + " p");
        EXPECT_AGREES(e.lower, t::at(ref, k + "_lower"), 1e-6, "ICC CI vs R psych", k + " lower");
        EXPECT_AGREES(e.upper, t::at(ref, k + "_upper"), 1e-6, "ICC CI vs R psych", k + " upper");
    }
}
