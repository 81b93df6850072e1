# stats.* and `soma stats`: reliability, agreement and correlation statistics for validation
# studies. The distribution functions use Boost.Math (header-only, Debian libboost-dev).
find_package(Boost 1.74 REQUIRED)
soma_node_family(stats
  SOURCES distributions.cpp descriptive.cpp normality.cpp correlation.cpp ttest.cpp icc.cpp agreement.cpp
          regression.cpp table.cpp report.cpp stats_analyses.cpp stats_nodes.cpp stats_command.cpp
  LINK soma_io soma_graph Eigen3::Eigen
  PRIVATE Boost::headers CLI11::CLI11)
