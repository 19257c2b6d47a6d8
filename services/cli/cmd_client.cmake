# The client subcommands (cmd_tasks, cmd_pools, cmd_world, cmd_events) talk to the running stack.
target_link_libraries(actionpool PRIVATE actionpool::cli_client)
