target_link_libraries(actionpool PRIVATE actionpool::diagram)
