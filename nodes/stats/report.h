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
    std::string id; ///< file stem of its CSV, and the HTML anchor
    std::string title;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::string note;
};

struct ScatterPlot {
    std::string id, title, xLabel, yLabel;
    Sample x, y;
    bool regressionLine = true; ///< least-squares line, with r and n in the legend
};

struct BlandAltmanPlot {
    std::string id, title, unit;
    BlandAltman analysis;
};

/// \brief Numbers in tables: up to `digits` significant digits, "NA" for NaN. CSVs use 10 digits
/// so that nothing is lost to rounding; HTML tables use 4.
/// \param value  any number; infinities read "Inf" and "-Inf"
/// \param digits significant digits (printf's %g precision)
std::string formatNumber(double value, int digits);

/// \brief Text with & < > " ' escaped, for HTML text and attribute values.
/// \param text any text
std::string escapeHtml(const std::string& text);

/// \brief One row of descriptive statistics per sample.
/// \param id     the table's CSV stem and anchor
/// \param names  one per row
/// \param rows   the statistics, as many as names
/// \param digits significant digits of the numbers (10 for CSV, as every caller but the HTML)
ReportTable descriptivesTable(const std::string& id, const std::vector<std::string>& names,
                              const std::vector<Descriptives>& rows, int digits = 10);
/// \brief The six ICCs of one measurement with their F tests and intervals.
/// \param id          the table's CSV stem and anchor
/// \param measurement named in the title
/// \param icc         intraclassCorrelation's result
/// \param digits      significant digits of the numbers (10 for CSV, as every caller but the HTML)
ReportTable iccTable(const std::string& id, const std::string& measurement, const IccResult& icc, int digits = 10);
/// \brief A correlation matrix as a table: one row per variable, each cell "r (p P, n N)".
/// \param id     the table's CSV stem and anchor
/// \param m      correlationMatrix's result
/// \param digits significant digits of the numbers (10 for CSV, as every caller but the HTML)
ReportTable correlationTable(const std::string& id, const CorrelationMatrix& m, int digits = 10);
/// \brief The coefficients of a regression, with the fit's R^2 and F test in the note.
/// \param id       the table's CSV stem and anchor
/// \param response named in the title
/// \param fit      linearRegression's result
/// \param digits   significant digits of the numbers (10 for CSV, as every caller but the HTML)
ReportTable regressionTable(const std::string& id, const std::string& response, const LinearRegression& fit,
                            int digits = 10);
/// \brief One row of Bland-Altman results per measurement.
/// \param id     the table's CSV stem and anchor
/// \param names  one per row
/// \param rows   the analyses, as many as names
/// \param digits significant digits of the numbers (10 for CSV, as every caller but the HTML)
ReportTable blandAltmanTable(const std::string& id, const std::vector<std::string>& names,
                             const std::vector<BlandAltman>& rows, int digits = 10);

/// \brief A scatter plot as standalone SVG.
/// \param plot the points, labels and whether to draw the least-squares line
/// \throw StatsError when x and y differ in length or are empty
std::string scatterSvg(const ScatterPlot& plot);
/// \brief A Bland-Altman plot (differences against means, bias and limits) as standalone SVG.
/// \param plot the analysis and its labels
/// \throw StatsError when the analysis holds no data
std::string blandAltmanSvg(const BlandAltmanPlot& plot);

class Report {
public:
    /// \brief An empty report.
    /// \param title the HTML page's title and heading
    explicit Report(std::string title);
    /// \brief Appends a paragraph.
    /// \param text plain text (escaped when written)
    void addParagraph(std::string text);
    /// \brief Appends a table (and its CSV for writeCsvTables).
    /// \param table the table; its id names its CSV
    void addTable(ReportTable table);
    /// \brief Appends a scatter plot (drawn when html() runs).
    /// \param plot the plot
    void addScatter(ScatterPlot plot);
    /// \brief Appends a Bland-Altman plot (drawn when html() runs).
    /// \param plot the plot
    void addBlandAltman(BlandAltmanPlot plot);

    /// \brief One `<id>.csv` per table into `directory` (created if needed); returns the paths.
    /// \param directory the folder
    /// \throw StatsError when a file cannot be opened or written; std::filesystem::filesystem_error
    ///        when the folder cannot be made
    std::vector<std::string> writeCsvTables(const std::string& directory) const;
    /// \brief The whole report as one self-contained HTML page.
    /// \throw StatsError as scatterSvg and blandAltmanSvg for a plot without data
    std::string html() const;
    /// \brief Writes html() to `path`, creating its folder.
    /// \param path the HTML file, replaced
    /// \throw StatsError when the file cannot be opened or written, or as html();
    ///        std::filesystem::filesystem_error when the folder cannot be made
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

} // namespace soma::stats
