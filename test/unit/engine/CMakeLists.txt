actionpool_test_folder(engine LIBS actionpool::engine OPTIONAL_LIBS actionpool::utasks)
