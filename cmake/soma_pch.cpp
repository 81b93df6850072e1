// The unit that owns Somagraph's precompiled header (cmake/SomaPch.cmake); it defines nothing.
