# `actionpool demo` runs the Action pool engine with the aPlan interpreter and the basic uTasks, on
# the demo's straight-line resource (services/cli/demo, not part of the product libraries).
target_link_libraries(actionpool PRIVATE actionpool::demo actionpool::engine actionpool::utasks)
