# fit.body: the template fitted to built-in, MakeHuman and SMPL bodies (landmarks against their
# truth), refusals and bad input.
soma_test(nodes_fit_tests SOURCES test_body_fit.cpp LINK soma_nodes_fit soma_hw PROPERTIES TIMEOUT 900)
