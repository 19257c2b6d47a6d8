actionpool_test_folder(engine LIBS actionpool::engine actionpool::demo OPTIONAL_LIBS actionpool::utasks)
