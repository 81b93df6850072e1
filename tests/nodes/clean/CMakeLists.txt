# clean.scan on synthetic scans with known truth (phantoms; MakeHuman from ../shared/data when
# present), on the virtual scanner's defects, and on bad input; the outward-winding votes.
soma_test(nodes_clean_tests SOURCES synthetic_scan.cpp test_clean.cpp test_orientation.cpp test_sparse_scan.cpp
          test_scan_defects.cpp LINK soma_nodes)
