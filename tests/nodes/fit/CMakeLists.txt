# fit.body: the template fitted to built-in and MakeHuman bodies (landmarks against their truth),
# refusals and bad input; pipelines/table1_file.yaml on a virtual scan file against its truth.
# MakeHuman's two fits take minutes under the sanitizers: they run with the long suite.
soma_test(nodes_fit_tests BINARY SOURCES test_body_fit.cpp test_table1_file.cpp
  LINK soma_nodes soma_hw
  LONG BodyFit.RefusesMakeHumanBodiesItCannotFollowAndSaysWhy
  PROPERTIES TIMEOUT 900)
