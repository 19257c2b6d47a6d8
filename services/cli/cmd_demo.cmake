# `actionpool demo` runs the Action pool engine with the aPlan interpreter and the basic uTasks.
target_link_libraries(actionpool PRIVATE actionpool::engine actionpool::utasks)
