# services/diagram: the Task's graphical representation (thesis §5.6.2) as SVG — shared by the
# `actionpool diagram` command and the gateway.
actionpool_library(diagram
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/task_diagram.cpp
  PUBLIC_DEPS actionpool::proto)
