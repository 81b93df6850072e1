# The port value types (Mesh, Grid, GridStack, Points, Graph, Landmarks, Table, Document) and
# their files.
soma_node_family(values
  SOURCES values.cpp mesh_stats.cpp table_value.cpp landmarks_value.cpp graph_value.cpp document_value.cpp
          points_value.cpp grid_stack_value.cpp
  LINK soma_graph soma_io soma_vdb soma_geometry
  PRIVATE nlohmann_json::nlohmann_json)
