#pragma once
/// \file report.h
/// \brief Validation report: CSV tables and one self-contained HTML page with inline SVG
/// scatter and Bland-Altman plots (no scripts, no fonts or styles fetched from anywhere).

#include "nodes/stats/agreement.h"
#include "nodes/stats/correlation.h"
#include "nodes/stats/descriptive.h"
#include "nodes/stats/icc.h"
#include "nodes/stats/normality.h"
#include "nodes/stats/regression.h"
#include "nodes/stats/ttest.h"

#include <string>
#include <vector>

namespace soma::stats {

struct ReportTable {
    std::string id;     ///< file stem of its CSV, and the HTML anchor
    std::string title;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::string note;
};

struct ScatterPlot {
    std::string id, title, xLabel, yLabel;
    Sample x, y;
    bool regressionLine = true;  ///< least-squares line, with r and n in the legend
};

struct BlandAltmanPlot {
    std::string id, title, unit;
    BlandAltman analysis;
};

/// Numbers in tables: up to `digits` significant digits, "NA" for NaN. CSVs use 10 digits
/// so that nothing is lost to rounding; HTML tables use 4.
std::string formatNumber(double value, int digits);

/// Text with & < > " ' escaped, for HTML text and attribute values.
std::string escapeHtml(const std::string& text);

ReportTable descriptivesTable(const std::string& id, const std::vector<std::string>& names,
                              const std::vector<Descriptives>& rows, int digits = 10);
ReportTable iccTable(const std::string& id, const std::string& measurement, const IccResult& icc,
                     int digits = 10);
ReportTable correlationTable(const std::string& id, const CorrelationMatrix& m, int digits = 10);
ReportTable regressionTable(const std::string& id, const std::string& response,
                            const LinearRegression& fit, int digits = 10);
ReportTable blandAltmanTable(const std::string& id, const std::vector<std::string>& names,
                             const std::vector<BlandAltman>& rows, int digits = 10);

std::string scatterSvg(const ScatterPlot& plot);
std::string blandAltmanSvg(const BlandAltmanPlot& plot);

class Report {
public:
    explicit Report(std::string title);
    void addParagraph(std::string text);
    void addTable(ReportTable table);
    void addScatter(ScatterPlot plot);
    void addBlandAltman(BlandAltmanPlot plot);

    /// One `<id>.csv` per table into `directory` (created if needed); returns the paths.
    std::vector<std::string> writeCsvTables(const std::string& directory) const;
    std::string html() const;
    void writeHtml(const std::string& path) const;

private:
    struct Block {
        enum Kind { Paragraph, Table, Scatter, Agreement } kind;
        std::size_t index;
    };
    std::string title_;
    std::vector<std::string> paragraphs_;
    std::vector<ReportTable> tables_;
    std::vector<ScatterPlot> scatters_;
    std::vector<BlandAltmanPlot> agreements_;
    std::vector<Block> order_;
};

}  // namespace soma::stats
