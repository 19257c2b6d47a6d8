# actionpool::sim: the HAL uTask tests render with the simulated camera and run on SimRobot;
# actionpool::engine: aPlans with these uTasks run in the interpreter.
actionpool_test_folder(utasks LIBS actionpool::utasks OPTIONAL_LIBS actionpool::sim actionpool::engine)
