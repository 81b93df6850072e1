# vdb_tests: the area projection transform against closed forms and a brute-force reference, its
# medial-axis relation (thesis Figure 12), robustness to holes (Figure 21; shared data: the
# armadillo, a MakeHuman body), output sparsity and the Fourier route; fast marching and minimal
# paths, the Hessian and vesselness against closed forms.
soma_test(vdb_tests
  SOURCES test_apt_values.cpp test_apt_reference.cpp test_apt_multiscale.cpp test_apt_medial_axis.cpp test_apt_holes.cpp
          test_apt_pruning.cpp test_apt_fourier.cpp test_fast_marching.cpp test_vesselness.cpp
  LINK soma_vdb soma_hw)
