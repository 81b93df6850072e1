#include "nodes/stats/distributions.h"
#include "nodes/stats/normality.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace soma::stats;
namespace t = soma::stats::test;

TEST(Distributions, KnownValues) {
    EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-15);
    EXPECT_NEAR(studentTQuantile(0.975, 10), 2.2281388519862744, 1e-14); // R: qt(0.975, 10)
    // Marsaglia, Tsang & Wang (2003), their example: K(10, 0.274) = 0.6284796154565043.
    EXPECT_NEAR(kolmogorovSmirnovCdf(10, 0.274), 0.6284796154565043, 1e-13);
    // Limiting distribution: P(K > 1.3581) = 0.05 (the familiar 5 % critical value).
    EXPECT_NEAR(kolmogorovSf(1.3580986393225507), 0.05, 1e-12);
    EXPECT_NEAR(kolmogorovCdf(0.5) + kolmogorovSf(0.5), 1.0, 1e-15);
    const double tq = studentTQuantile(0.5 + 5e-7, 3);
    EXPECT_NEAR(fisherFQuantile(1e-6, 1, 3) / (tq * tq), 1.0, 1e-9);
}

TEST(Distributions, LillieforsApproximationAgainstMonteCarlo) {
    // The Dallal-Wilkinson formula is itself a fit to simulation; check it against a fresh
    // simulation of D for normal samples with estimated mean and SD: at the simulated 90th,
    // 95th and 99th percentiles of D its p should read 0.10, 0.05 and 0.01. (Lilliefors'
    // 1967 table, from 1000 samples, is too coarse to serve here.)
    for (int n : {20, 50, 200}) {
        std::vector<double> ds;
        for (unsigned rep = 0; rep < 20000; ++rep)
            ds.push_back(kolmogorovSmirnovNormality(t::normalSample(n, 0.0, 1.0, 1000u + rep)).d);
        std::sort(ds.begin(), ds.end());
        for (auto [level, tol] : {std::pair{0.10, 0.01}, std::pair{0.05, 0.006}, std::pair{0.01, 0.003}}) {
            const double d = ds[static_cast<std::size_t>((1.0 - level) * ds.size())];
            EXPECT_NEAR(lillieforsP(static_cast<std::size_t>(n), d), level, tol) << "n = " << n << ", D = " << d;
            t::record("Lilliefors p vs Monte Carlo (abs)",
                      std::fabs(lillieforsP(static_cast<std::size_t>(n), d) - level));
        }
    }
}

TEST(Distributions, QuantilesAgreeWithR) {
    const auto rscript = t::rscriptWithPsych();
    if (!rscript) GTEST_SKIP() << "Rscript not found (apt-get install r-base-core r-cran-psych)";
    Sample x(4), df1(4), df2(4), prob(4), n(4);
    x << -3.7, 0.3, 2.4, 12.0;
    df1 << 1, 4, 17, 120;
    df2 << 3, 12, 40, 1000;
    // Not 1e-6 for the first point: R's qf(1e-6, 1, 3) is off by 2e-5 relative there (it goes
    // through qbeta); the identity F(1, d) = t(d)^2 confirms Boost's value (KnownValues).
    prob << 1e-3, 0.05, 0.3, 0.999999;
    n << 5, 20, 50, 100;
    const auto ref = t::rPsych(*rscript, "distributions " + t::writeCsv("distr.csv", {"x", "df1", "df2", "prob", "n"},
                                                                        {x, df1, df2, prob, n}));
    for (int i = 0; i < x.size(); ++i) {
        const std::string s = std::to_string(i);
        EXPECT_AGREES(studentTQuantile(prob(i), df1(i)), t::at(ref, "t_ppf_" + s), 1e-12, "distribution vs R",
                      "qt " + s);
        // R's qf loses ~1e-10 in the lower tail (qbeta inversion), hence 1e-9 here.
        EXPECT_AGREES(fisherFQuantile(prob(i), df1(i), df2(i)), t::at(ref, "f_ppf_" + s), 1e-9, "F quantile vs R",
                      "qf " + s);
        EXPECT_AGREES(studentTSf(x(i), df1(i)), t::at(ref, "t_sf_" + s), 1e-12, "distribution vs R", "pt " + s);
        EXPECT_AGREES(fisherFSf(std::fabs(x(i)), df1(i), df2(i)), t::at(ref, "f_sf_" + s), 1e-12, "distribution vs R",
                      "pf " + s);
    }
}

TEST(Distributions, AgreeWithScipy) {
    const auto python = t::pythonWithScipy();
    if (!python) GTEST_SKIP() << "python3 with scipy not found (apt-get install python3-scipy)";
    // Points across centre and tails, small and large df, small and moderate n.
    Sample x(8), df1(8), df2(8), prob(8), n(8);
    x << -3.7, -1.2, 0.3, 1.5, 2.4, 4.9, 7.5, 12.0;
    df1 << 1, 2.5, 4, 9, 17, 29, 58, 120;
    df2 << 3, 5, 12, 28, 40, 87, 150, 1000;
    prob << 1e-6, 0.01, 0.05, 0.3, 0.5, 0.9, 0.975, 0.999999;
    n << 5, 10, 20, 30, 50, 100, 400, 1986;
    const auto ref = t::scipy(
        *python, "distributions " + t::writeCsv("dist.csv", {"x", "df1", "df2", "prob", "n"}, {x, df1, df2, prob, n}));
    for (int i = 0; i < x.size(); ++i) {
        const std::string s = std::to_string(i);
        const double ax = std::fabs(x(i));
        EXPECT_AGREES(normalCdf(x(i)), t::at(ref, "norm_cdf_" + s), 1e-12, "distribution vs SciPy", "normal cdf " + s);
        EXPECT_AGREES(normalSf(x(i)), t::at(ref, "norm_sf_" + s), 1e-12, "distribution vs SciPy", "normal sf " + s);
        EXPECT_AGREES(normalQuantile(prob(i)), t::at(ref, "norm_ppf_" + s), 1e-12, "distribution vs SciPy",
                      "normal ppf " + s);
        EXPECT_AGREES(studentTCdf(x(i), df1(i)), t::at(ref, "t_cdf_" + s), 1e-10, "distribution vs SciPy",
                      "t cdf " + s);
        EXPECT_AGREES(studentTSf(x(i), df1(i)), t::at(ref, "t_sf_" + s), 1e-10, "distribution vs SciPy", "t sf " + s);
        // SciPy 1.10's t.ppf (Cephes stdtrit) is good to only ~3e-9 here; R's qt agrees with
        // Boost to 1e-15 (checked below), so SciPy gets a looser bound for this one function.
        if (prob(i) != 0.5)
            EXPECT_AGREES(studentTQuantile(prob(i), df1(i)), t::at(ref, "t_ppf_" + s), 1e-8, "t quantile vs SciPy",
                          "t ppf " + s);
        EXPECT_AGREES(fisherFSf(ax, df1(i), df2(i)), t::at(ref, "f_sf_" + s), 1e-10, "distribution vs SciPy",
                      "F sf " + s);
        EXPECT_AGREES(fisherFQuantile(prob(i), df1(i), df2(i)), t::at(ref, "f_ppf_" + s), 1e-10,
                      "distribution vs SciPy", "F ppf " + s);
        EXPECT_AGREES(chiSquaredSf(ax, df1(i)), t::at(ref, "chi2_sf_" + s), 1e-10, "distribution vs SciPy",
                      "chi2 sf " + s);
        EXPECT_AGREES(kolmogorovSf(ax / 2), t::at(ref, "kolmogorov_sf_" + s), 1e-10, "distribution vs SciPy",
                      "Kolmogorov sf " + s);
        const double ksRef = t::at(ref, "kstwo_sf_" + s);
        // Far-tail values (< 1e-8) are 1 - K and carry K's absolute error only.
        EXPECT_NEAR(kolmogorovSmirnovP(static_cast<std::size_t>(n(i)), ax / 10), ksRef, 1e-10 + 1e-6 * ksRef)
            << "KS sf " << s;
        if (ksRef > 1e-8)
            t::record("KS exact p vs SciPy (p>1e-8)",
                      t::relativeDifference(kolmogorovSmirnovP(static_cast<std::size_t>(n(i)), ax / 10), ksRef));
    }
}
