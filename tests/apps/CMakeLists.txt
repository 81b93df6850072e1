# The soma program's command line: every command, its errors and exit codes, run as a child
# process; docs/nodes.md against `soma nodes --markdown`.
soma_test(apps_tests BINARY SOURCES test_cli.cpp LINK soma_nodes)
