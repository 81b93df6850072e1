// The validation cohort, ISO 20685-1 agreement per measurement, and the report files.
#include "nodes/measure/validation.h"

#include "nodes/stats/agreement.h"
#include "nodes/stats/distributions.h"
#include "nodes/stats/report.h"
#include "nodes/stats/stats_error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace soma::measure {
namespace {

/// Bodies from thin to obese for both sexes, before the ANSUR II draws.
const std::vector<std::string> kPresets = {"female-thin",   "female-average", "female-obese",
                                           "male-athletic", "male-average",   "male-obese"};
/// ISO 20685-1's scanning posture and two common deviations from it.
const std::vector<std::string> kPoses = {"standard", "arms-relaxed", "legs-apart"};

std::ofstream openForWriting(const std::filesystem::path& file) {
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file);
    if (!out) throw std::runtime_error(file.string() + ": cannot write");
    return out;
}

std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string number(double v, int decimals) {
    return std::isnan(v) ? std::string() : fmt::format("{:.{}f}", v, decimals);
}

} // namespace

std::vector<CohortSubject> validationCohort(std::size_t count, std::uint64_t seed,
                                            const std::vector<std::string>& poses) {
    const std::vector<std::string>& cycle = poses.empty() ? kPoses : poses;
    std::vector<CohortSubject> cohort;
    for (std::size_t i = 0; i < count; ++i) {
        CohortSubject s;
        s.id = fmt::format("s{:02d}", i + 1);
        s.preset = i < kPresets.size() ? kPresets[i] : (i % 2 ? "ansur-male" : "ansur-female");
        s.pose = cycle[i % cycle.size()];
        s.seed = seed * 1000 + i + 1; // distinct scans and ANSUR draws per subject and cohort seed
        cohort.push_back(std::move(s));
    }
    return cohort;
}

bool withinAllowableError(double ciLowerMm, double ciUpperMm, double allowableMm) {
    return ciLowerMm >= -allowableMm && ciUpperMm <= allowableMm;
}

std::size_t MeasurementAgreement::missingCount() const {
    std::size_t total = 0;
    for (const auto& [reason, count] : missing) total += count;
    return total;
}

MeasurementAgreement agreementOf(const Definition& definition, const std::vector<PairedMeasurement>& pairs,
                                 double confidence) {
    MeasurementAgreement m;
    m.id = definition.id, m.table1 = definition.table1, m.allowableMm = definition.allowableError * 1e3;
    double sum = 0, sumAbs = 0;
    for (const PairedMeasurement& p : pairs) {
        if (p.id != definition.id) continue;
        if (!p.measured()) {
            ++m.missing[p.missingReason];
            continue;
        }
        m.truthMm.push_back(p.truthMm), m.scanMm.push_back(p.scanMm);
        sum += p.scanMm - p.truthMm, sumAbs += std::abs(p.scanMm - p.truthMm);
    }
    m.n = m.truthMm.size();
    if (m.n == 0) {
        m.meanDifferenceMm = m.sdMm = m.maeMm = m.ciLowerMm = m.ciUpperMm = NAN;
        m.verdict = "n/a (never measured)";
        return m;
    }
    const double n = double(m.n);
    m.meanDifferenceMm = sum / n, m.maeMm = sumAbs / n;
    double squares = 0;
    for (std::size_t i = 0; i < m.n; ++i) squares += std::pow(m.scanMm[i] - m.truthMm[i] - m.meanDifferenceMm, 2);
    if (m.n < 2) {
        m.sdMm = m.ciLowerMm = m.ciUpperMm = NAN;
        m.verdict = "n/a (one subject: no interval)";
        return m;
    }
    m.sdMm = std::sqrt(squares / (n - 1));
    double halfWidth = stats::studentTQuantile(0.5 + confidence / 2, n - 1) * m.sdMm / std::sqrt(n);
    m.ciLowerMm = m.meanDifferenceMm - halfWidth, m.ciUpperMm = m.meanDifferenceMm + halfWidth;
    m.verdict = withinAllowableError(m.ciLowerMm, m.ciUpperMm, m.allowableMm) ? "pass" : "fail";
    return m;
}

CohortAgreement cohortAgreement(const std::vector<Definition>& definitions, const std::vector<PairedMeasurement>& pairs,
                                double confidence) {
    CohortAgreement c;
    double sumAbs = 0;
    for (const Definition& d : definitions) {
        MeasurementAgreement m = agreementOf(d, pairs, confidence);
        c.pairs += m.n, c.missing += m.missingCount();
        if (!std::isnan(m.maeMm)) sumAbs += m.maeMm * double(m.n);
        c.passing += m.verdict == "pass", c.failing += m.verdict == "fail";
        c.undecided += m.verdict != "pass" && m.verdict != "fail";
        c.measurements.push_back(std::move(m));
    }
    c.overallMaeMm = c.pairs ? sumAbs / double(c.pairs) : NAN;
    return c;
}

void writePairsCsv(const std::filesystem::path& file, const std::vector<PairedMeasurement>& pairs) {
    std::ofstream out = openForWriting(file);
    out << "subject,measurement,truth [mm],scan [mm],difference [mm],status,truth qc,scan qc\n";
    for (const PairedMeasurement& p : pairs) {
        double difference = p.measured() ? p.scanMm - p.truthMm : NAN;
        out << quoted(p.subject) << ',' << quoted(p.id) << ',' << number(p.truthMm, 6) << ',' << number(p.scanMm, 6)
            << ',' << number(difference, 6) << ',' << quoted(p.measured() ? "measured" : "missing: " + p.missingReason)
            << ',' << quoted(p.truthQc) << ',' << quoted(p.scanQc) << '\n';
    }
    if (!out) throw std::runtime_error(file.string() + ": write failed");
}

void writeAgreementCsv(const std::filesystem::path& file, const CohortAgreement& agreement) {
    std::ofstream out = openForWriting(file);
    out << "measurement,n,missing,mean difference [mm],SD [mm],MAE [mm],CI lower [mm],CI upper [mm],allowable error "
           "[mm],verdict\n";
    for (const MeasurementAgreement& m : agreement.measurements)
        out << quoted(m.id) << ',' << m.n << ',' << m.missingCount() << ',' << number(m.meanDifferenceMm, 6) << ','
            << number(m.sdMm, 6) << ',' << number(m.maeMm, 6) << ',' << number(m.ciLowerMm, 6) << ','
            << number(m.ciUpperMm, 6) << ',' << number(m.allowableMm, 1) << ',' << quoted(m.verdict) << '\n';
    if (!out) throw std::runtime_error(file.string() + ": write failed");
}

namespace {

std::string cohortSection(const RunDescription& run) {
    std::ostringstream s;
    s << "| subject | body | posture | seed | wall time (s) | nodes computed |\n|---|---|---|---|---|---|\n";
    for (const CohortSubject& c : run.subjects) {
        auto t = run.subjectSeconds.find(c.id);
        auto k = run.subjectComputed.find(c.id);
        s << "| " << c.id << " | " << c.preset << " | " << c.pose << " | " << c.seed << " | "
          << (t == run.subjectSeconds.end() ? std::string("-") : number(t->second, 1)) << " | "
          << (k == run.subjectComputed.end() ? std::string("-") : std::to_string(k->second)) << " |\n";
    }
    return s.str();
}

std::string agreementTable(const CohortAgreement& a) {
    std::ostringstream s;
    s << "| measurement | Table 1 | n | missing | mean diff (mm) | SD (mm) | MAE (mm) | 95% CI of mean diff (mm) | "
         "allowable (mm) | ISO 20685-1 |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const MeasurementAgreement& m : a.measurements) {
        std::string ci =
            std::isnan(m.ciLowerMm) ? "-" : "[" + number(m.ciLowerMm, 2) + ", " + number(m.ciUpperMm, 2) + "]";
        s << "| " << m.id << " | " << m.table1 << " | " << m.n << " | " << m.missingCount() << " | "
          << number(m.meanDifferenceMm, 2) << " | " << number(m.sdMm, 2) << " | " << number(m.maeMm, 2) << " | " << ci
          << " | +-" << number(m.allowableMm, 0) << " | " << (m.verdict == "pass" ? "**pass**" : m.verdict) << " |\n";
    }
    return s.str();
}

std::string missingSection(const CohortAgreement& a) {
    std::ostringstream s;
    for (const MeasurementAgreement& m : a.measurements)
        for (const auto& [reason, count] : m.missing) s << "- " << m.id << ": " << count << " x " << reason << "\n";
    return s.str().empty() ? "None.\n" : s.str();
}

/// For each failing measurement, the subjects with the largest differences: where to look for why.
std::string worstSection(const CohortAgreement& a, const std::vector<PairedMeasurement>& pairs,
                         const RunDescription& run) {
    std::map<std::string, const CohortSubject*> subjects;
    for (const CohortSubject& c : run.subjects) subjects[c.id] = &c;
    std::ostringstream s;
    for (const MeasurementAgreement& m : a.measurements) {
        if (m.verdict != "fail") continue;
        std::vector<const PairedMeasurement*> mine;
        for (const PairedMeasurement& p : pairs)
            if (p.id == m.id && p.measured()) mine.push_back(&p);
        std::sort(mine.begin(), mine.end(),
                  [](auto* x, auto* y) { return std::abs(x->scanMm - x->truthMm) > std::abs(y->scanMm - y->truthMm); });
        s << "- " << m.id << ":";
        for (std::size_t i = 0; i < std::min<std::size_t>(3, mine.size()); ++i) {
            const CohortSubject* c = subjects.count(mine[i]->subject) ? subjects[mine[i]->subject] : nullptr;
            s << (i ? "," : "") << " " << mine[i]->subject
              << (c ? " (" + c->preset + ", " + c->pose + ")" : std::string()) << " "
              << fmt::format("{:+.1f} mm", mine[i]->scanMm - mine[i]->truthMm);
        }
        s << "\n";
    }
    return s.str().empty() ? "No measurement fails.\n" : s.str();
}

} // namespace

/// measure.standard's plausibility flags on both sides. On the truth side every flag is a false
/// alarm (the source body is measured exactly); on the scan side a flag is false when the value
/// is within its allowable error of the truth.
std::string implausibleSection(const CohortAgreement& a, const std::vector<PairedMeasurement>& pairs) {
    std::map<std::string, double> allowable;
    for (const MeasurementAgreement& m : a.measurements) allowable[m.id] = m.allowableMm;
    std::size_t values = 0, truthFlags = 0, scanFlags = 0, scanFalse = 0;
    std::set<std::string> subjects, flaggedSubjects;
    std::string lines;
    for (const PairedMeasurement& p : pairs) {
        subjects.insert(p.subject);
        if (!p.measured()) continue;
        ++values;
        const bool truthBad = p.truthQc.rfind("implausible", 0) == 0, scanBad = p.scanQc.rfind("implausible", 0) == 0;
        truthFlags += truthBad, scanFlags += scanBad;
        const bool close = std::abs(p.scanMm - p.truthMm) <= allowable[p.id];
        scanFalse += scanBad && close;
        if (truthBad || scanBad) {
            flaggedSubjects.insert(p.subject);
            lines += fmt::format("| {} | {} | {:.1f} | {:.1f} | {} | {} |\n", p.subject, p.id, p.truthMm, p.scanMm,
                                 truthBad ? p.truthQc : "", scanBad ? p.scanQc : "");
        }
    }
    std::string s = fmt::format(
        "{} measured values of {} subjects: {} flagged on the truth side (each a false alarm), {} on the scan side, of "
        "which {} within the allowable error of the truth (false alarms); {} subject{} with a flag.\n",
        values, subjects.size(), truthFlags, scanFlags, scanFalse, flaggedSubjects.size(),
        flaggedSubjects.size() == 1 ? "" : "s");
    if (!lines.empty())
        s += "\n| subject | measurement | truth mm | scan mm | truth qc | scan qc |\n|---|---|---|---|---|---|\n" +
             lines;
    return s;
}

std::string markdownReport(const CohortAgreement& a, const std::vector<PairedMeasurement>& pairs,
                           const RunDescription& run, const std::map<std::string, std::string>& plots) {
    std::ostringstream s;
    s << "Generated by `soma validate`. Each virtual subject is scanned with skin markers at its landmarks, then "
         "cleaned, remeshed watertight, segmented; the markers are found in the scan's gray levels and named, and the "
         "thesis's Table 1 is measured on the remeshed scan (measure.standard). The truth is the same definitions on "
         "the "
         "watertight source mesh with the true landmarks. Rerun: `"
      << run.command << "` (the disk cache makes a rerun with unchanged settings take seconds).\n\n";
    if (!run.note.empty()) s << run.note << "\n\n";
    s << "## Result\n\n"
      << fmt::format(
             "{} subjects, {} measurements: **{} pass** ISO 20685-1, {} fail, {} undecided (never measured or one "
             "subject). Overall mean absolute error {} mm over {} scan/truth pairs; {} subject x measurement cells "
             "missing (reasons below).\n\n",
             run.subjects.size(), a.measurements.size(), a.passing, a.failing, a.undecided, number(a.overallMaeMm, 2),
             a.pairs, a.missing)
      << "Differences are scan - truth. The 95% interval is the mean difference -+ t(0.975, n-1) SD / sqrt(n); ISO "
         "20685-1 "
         "accepts a measurement when it lies within the maximum allowable error.\n\n"
      << agreementTable(a) << "\n## Largest differences of the failing measurements\n\n"
      << worstSection(a, pairs, run) << "\n## Missing measurements\n\n"
      << missingSection(a) << "\n## Implausible values\n\n"
      << implausibleSection(a, pairs) << "\n## Settings and runtime\n\n"
      << run.settings << "\n\n"
      << fmt::format("Total wall time {:.0f} s. Rerun: `{}`\n\n", run.totalSeconds, run.command) << cohortSection(run)
      << "\n## Bland-Altman plots\n\n";
    for (const MeasurementAgreement& m : a.measurements) {
        auto p = plots.find(m.id);
        if (p != plots.end()) s << "![" << m.id << "](" << p->second << ")\n";
    }
    return s.str();
}

std::string blandAltmanPlot(const MeasurementAgreement& m) {
    if (m.n < 3) return "";
    stats::Sample scan = Eigen::Map<const Eigen::VectorXd>(m.scanMm.data(), Eigen::Index(m.n));
    stats::Sample truth = Eigen::Map<const Eigen::VectorXd>(m.truthMm.data(), Eigen::Index(m.n));
    try {
        return stats::blandAltmanSvg({"ba-" + m.id, m.id + " (scan - truth)", "mm", stats::blandAltman(scan, truth)});
    } catch (const stats::StatsError&) {
        return ""; // differences without spread: no limits to draw
    }
}

} // namespace soma::measure
