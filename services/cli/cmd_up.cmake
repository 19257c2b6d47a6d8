# `actionpool up` / `down`: the launcher (services/launcher). The checkout is compiled in for
# db/cluster.sh and the shipped robot files.
target_link_libraries(actionpool PRIVATE actionpool::launcher)
target_compile_definitions(actionpool PRIVATE ACTIONPOOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
