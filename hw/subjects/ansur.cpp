// Plausible subjects from the ANSUR II summary statistics (hw/subjects/ansur_table.cpp).
#include "hw/subjects/ansur.h"
#include "geometry/constants.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace soma::hw {

namespace {

using Row = std::array<double, kAnsurColumns>;

BodyParameters fromColumns(Sex sex, const Row& mm) {
    BodyParameters p;
    p.sex = sex;
    p.stature = mm[0] / 1000, p.chestGirth = mm[1] / 1000, p.waistGirth = mm[2] / 1000, p.hipGirth = mm[3] / 1000;
    p.shoulderBreadth = mm[4] / 1000, p.upperArmLength = mm[5] / 1000, p.forearmLength = mm[6] / 1000;
    p.crotchHeight = mm[7] / 1000, p.thighGirth = mm[8] / 1000, p.calfGirth = mm[9] / 1000;
    p.upperArmGirth = mm[10] / 1000, p.forearmGirth = mm[11] / 1000, p.neckGirth = mm[12] / 1000;
    // Adiposity from BMI: 18.5 (lean) -> 0, 35 (obese class II) -> 1.
    double bmi = (mm[13] / 10) / (p.stature * p.stature);
    p.adiposity = std::clamp((bmi - 18.5) / (35 - 18.5), 0.0, 1.0);
    return p;
}

/// Box-Muller on 53-bit uniforms: the same numbers from the same engine on every platform
/// (std::normal_distribution's algorithm is left to the library).
double standardNormal(std::mt19937_64& engine) {
    auto uniform = [&] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
    double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * geometry::kPi * u2);
}

/// Lower Cholesky factor of a correlation matrix (positive definite: it comes from data).
std::array<Row, kAnsurColumns> cholesky(const double (&a)[kAnsurColumns][kAnsurColumns]) {
    std::array<Row, kAnsurColumns> l{};
    for (int i = 0; i < kAnsurColumns; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = a[i][j];
            for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
            l[i][j] = i == j ? std::sqrt(std::max(s, 1e-12)) : s / l[j][j];
        }
    return l;
}

} // namespace

BodyParameters ansurMeanBody(Sex sex) { return fromColumns(sex, ansurStatistics(sex).mean); }

BodyParameters drawAnsurBody(Sex sex, std::uint64_t seed) {
    const AnsurStatistics& st = ansurStatistics(sex);
    std::mt19937_64 engine(seed);
    Row z{};
    for (double& v : z) v = std::clamp(standardNormal(engine), -3.0, 3.0);
    std::array<Row, kAnsurColumns> l = cholesky(st.correlation);
    Row mm{};
    for (int i = 0; i < kAnsurColumns; ++i) {
        double c = 0;
        for (int k = 0; k <= i; ++k) c += l[i][k] * z[k];
        mm[i] = st.mean[i] + st.sd[i] * std::clamp(c, -3.0, 3.0);
    }
    return fromColumns(sex, mm);
}

} // namespace soma::hw
